//! Huge pages for large arrays written once into fresh memory: the file buffer of
//! `egregium_io::read`, the PLY and OBJ readers' position, offset and index arrays, the
//! corner buckets of [`diagnose`](crate::diagnose), egregium-subdivision's level arrays
//! (tens of MB each) and egregium-parametric's tessellated patch networks (a few MB each).
//! Used where the advice was measured to pay in a one-shot `egregium` process
//! (BENCHMARKS.md, "Huge-page advice: where it pays", the diagnosis's fourth round,
//! "Subdivision" and the teapot's third round), and nowhere else.
//!
//! Each of these arrays is written once into fresh memory, which Linux hands out one
//! 4 KiB page per fault; on this project's VM a fault costs 1.4–5 µs, and the file buffer
//! and soup of `igea_loop1.ply` (1 M triangles) are ~10 k pages. Backed by 2 MiB transparent
//! huge pages, they are a few dozen.
//!
//! [`advise_huge_pages`] asks for them with `madvise(MADV_HUGEPAGE)` on the 2 MiB-aligned
//! part of an allocation, before its pages are touched. It is a hint that changes no value:
//! with THP `never` it does nothing, with `madvise` (the Debian and Ubuntu default) it makes
//! these arrays behave as under `always`, except that with `defrag` at its default
//! (`madvise`) a fault in them may stall to compact memory rather than fall back to 4 KiB
//! pages at once.
//!
//! Only the first touch of a 2 MiB block faults it in, so capacity never written costs no
//! memory; a block the data ends in is backed whole, up to 2 MiB − 4 KiB more than 4 KiB
//! pages would take per array (the OBJ reader's estimated capacities). An advised vector
//! that outgrows its capacity grows through [`push_huge`]: `Vec`'s own growth cannot
//! `mremap` the advised block and copies it into unadvised memory (in a C test here, growing
//! 16 MiB to 32 took 15 ms instead of 0.1 ms). The advice belongs to the address range, not
//! the vector: memory the allocator keeps after the vector is freed (glibc's heap, below its
//! mmap threshold) stays advised for whatever it holds next; memory it unmaps loses it.
//! The aligned blocks are 2 MiB, the huge page of x86-64 and of 4 KiB-page arm64 and
//! riscv64; kernels with larger base pages (16 or 64 KiB on arm64, ppc64) have larger huge
//! pages, which these ranges rarely cover: there the hint is harmless and mostly idle.

/// Asks Linux to back the whole 2 MiB-aligned pages within `v`'s allocation (its capacity)
/// with transparent huge pages. Call it before the memory is first written: pages already
/// faulted in stay 4 KiB until `khugepaged` merges them. An allocation under 2 MiB holds no
/// aligned huge page, one under 4 MiB may hold none: those are left alone (no system call).
/// Pages outside the allocation are never advised; the advice outlives `v` (see the
/// [module](self) docs). Off Linux this does nothing.
pub fn advise_huge_pages<T>(v: &mut Vec<T>) {
    #[cfg(target_os = "linux")]
    {
        const HUGE: usize = 2 << 20;
        let start = v.as_mut_ptr() as usize;
        let end = start + v.capacity() * size_of::<T>();
        let (first, last) = (start.next_multiple_of(HUGE), end & !(HUGE - 1));
        if last > first {
            // SAFETY: `[first, last)` lies within `v`'s live allocation, which this process
            // owns; `MADV_HUGEPAGE` changes only how the kernel backs those pages, never their
            // contents or whether they are mapped. Its result is ignored: it is a hint (a
            // kernel without THP returns `EINVAL`, which changes nothing).
            #[allow(unsafe_code)]
            unsafe {
                libc::madvise(
                    first as *mut libc::c_void,
                    last - first,
                    libc::MADV_HUGEPAGE,
                );
            }
        }
    }
    #[cfg(not(target_os = "linux"))]
    let _ = v;
}

/// An empty vector with room for `n` elements, that room advised with [`advise_huge_pages`]
/// (for arrays filled by pushes, whose length is known or estimated up front; an estimate
/// that may fall short wants [`push_huge`]). Its capacity is `n`, as `Vec::with_capacity`.
pub fn with_huge_capacity<T>(n: usize) -> Vec<T> {
    let mut v = Vec::with_capacity(n);
    advise_huge_pages(&mut v);
    v
}

/// `v.push(x)`, except that a full `v` moves to a fresh allocation (twice the capacity)
/// advised with [`advise_huge_pages`], for arrays whose capacity was only estimated. Plain
/// growth would lose the advice and, worse, be slow: glibc's `realloc` of a large block
/// is an `mremap`, which the advice defeats (it split the block's mapping in three), so it
/// falls back to a fresh 4 KiB-page block and a copy anyway.
///
/// # Panics
///
/// As `Vec::push`, if the new capacity exceeds `isize::MAX` bytes.
#[inline]
pub fn push_huge<T>(v: &mut Vec<T>, x: T) {
    if v.len() == v.capacity() {
        grow_huge(v);
    }
    v.push(x);
}

/// Moves `v` to an advised allocation of twice its capacity (at least 4 elements).
#[cold]
#[inline(never)]
fn grow_huge<T>(v: &mut Vec<T>) {
    let mut w = with_huge_capacity(v.capacity().saturating_mul(2).max(4));
    w.append(v);
    *v = w;
}

#[cfg(test)]
mod tests {
    use super::{advise_huge_pages, push_huge, with_huge_capacity};

    /// The 2 MiB-aligned part `[first, last)` of `v`'s allocation.
    fn aligned_part<T>(v: &Vec<T>) -> (usize, usize) {
        const HUGE: usize = 2 << 20;
        let start = v.as_ptr() as usize;
        let end = start + v.capacity() * size_of::<T>();
        (start.next_multiple_of(HUGE), end & !(HUGE - 1))
    }

    #[test]
    fn advice_changes_no_value() {
        // Values written before the advice are the ones it could change (a destructive
        // advice such as MADV_DONTNEED zeroes them): 8 MiB, so it holds aligned blocks, of
        // values that are not zero.
        let value = |i: usize| (i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
        let mut w: Vec<u64> = (0..1usize << 20).map(value).collect();
        let (first, last) = aligned_part(&w);
        assert!(
            last > first,
            "an 8 MiB allocation holds an aligned 2 MiB block"
        );
        advise_huge_pages(&mut w);
        assert!(w.iter().enumerate().all(|(i, &x)| x == value(i)));
        // The advice was given (else the check above tested nothing).
        #[cfg(target_os = "linux")]
        match advised_ranges() {
            Some(ranges) => assert!(
                ranges.iter().any(|&(a, b)| a <= first && b >= last),
                "{first:#x}..{last:#x} not advised: {ranges:x?}"
            ),
            None => eprintln!(
                "advice_changes_no_value: SKIPPED the check that the advice was given: this \
                 kernel has no transparent huge pages"
            ),
        }
        let n = 1 << 18;
        let mut pushed = with_huge_capacity::<[f64; 3]>(n);
        assert!(pushed.is_empty() && pushed.capacity() >= n);
        pushed.extend((0..n).map(|i| [i as f64; 3]));
        assert!(pushed.iter().enumerate().all(|(i, x)| *x == [i as f64; 3]));
        let mut empty: Vec<u8> = Vec::new();
        advise_huge_pages(&mut empty);
        assert!(empty.is_empty());
        let mut zst = vec![(); 1 << 30];
        advise_huge_pages(&mut zst);
        assert_eq!(zst.len(), 1 << 30);
    }

    #[test]
    fn push_huge_keeps_values_and_grows_by_doubling() {
        let mut v = Vec::new();
        let mut caps = Vec::new();
        for i in 0..100_000u32 {
            push_huge(&mut v, i);
            if caps.last() != Some(&v.capacity()) {
                caps.push(v.capacity());
            }
        }
        assert!(v.iter().enumerate().all(|(i, &x)| x as usize == i));
        assert_eq!(caps[0], 4);
        assert!(caps.windows(2).all(|w| w[1] == 2 * w[0]), "{caps:?}");
        let mut zst = Vec::new();
        for _ in 0..10 {
            push_huge(&mut zst, ());
        }
        assert_eq!(zst.len(), 10);
    }

    /// The `[start, end)` ranges of this process's mappings that carry `MADV_HUGEPAGE`
    /// (`hg` in `/proc/self/smaps`), or `None` where the kernel has no THP to advise.
    ///
    /// # Panics
    /// Where the kernel has THP but `/proc/self/smaps` cannot be read (a failure to check
    /// is not a skip).
    #[cfg(target_os = "linux")]
    fn advised_ranges() -> Option<Vec<(usize, usize)>> {
        if !std::path::Path::new("/sys/kernel/mm/transparent_hugepage/enabled").exists() {
            return None;
        }
        let smaps = std::fs::read_to_string("/proc/self/smaps")
            .unwrap_or_else(|e| panic!("/proc/self/smaps: {e}"));
        let mut ranges = Vec::new();
        let mut current = None;
        for line in smaps.lines() {
            if let Some(flags) = line.strip_prefix("VmFlags:") {
                if flags.split_whitespace().any(|f| f == "hg") {
                    ranges.extend(current);
                }
            } else if let Some((range, _)) = line.split_once(' ')
                && let Some((a, b)) = range.split_once('-')
                && let (Ok(a), Ok(b)) = (usize::from_str_radix(a, 16), usize::from_str_radix(b, 16))
            {
                current = Some((a, b));
            }
        }
        Some(ranges)
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn advice_covers_exactly_the_aligned_part() {
        const HUGE: usize = 2 << 20;
        // Over glibc's largest mmap threshold (32 MiB), so a mapping of its own, never memory
        // another test advised; not a multiple of 2 MiB, so its ends are rarely aligned, and
        // their pages, the allocation's own and unadvised, part the advised mapping from any
        // neighbour's.
        let v = with_huge_capacity::<u8>(20 * HUGE + 12345);
        let start = v.as_ptr() as usize;
        let end = start + v.capacity();
        let (first, last) = aligned_part(&v);
        let Some(ranges) = advised_ranges() else {
            eprintln!(
                "advice_covers_exactly_the_aligned_part: SKIPPED: this kernel has no \
                 transparent huge pages (no /sys/kernel/mm/transparent_hugepage)"
            );
            return;
        };
        let hit: Vec<_> = ranges
            .iter()
            .filter(|&&(a, b)| a < end && b > start)
            .collect();
        assert_eq!(hit.len(), 1, "{start:#x}..{end:#x}: {hit:x?}");
        let (a, b) = *hit[0];
        // Never a page outside the allocation; all of its aligned part.
        assert!(
            a == first || (start.is_multiple_of(HUGE) && a < first),
            "{a:#x} vs {first:#x}"
        );
        assert!(
            b == last || (end.is_multiple_of(HUGE) && b > last),
            "{b:#x} vs {last:#x}"
        );
    }
}
