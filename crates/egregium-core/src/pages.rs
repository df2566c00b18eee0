//! Huge pages for large arrays that are written once, front to back or scattered: the
//! builds' per-corner arrays here, and the readers' file buffer and soup arrays.
//!
//! A build writes each of its per-corner arrays once into fresh memory, which Linux hands
//! out one 4 KiB page per fault. On this project's VM a fault costs 1.4–5 µs, and the
//! half-edge mesh of 1 M triangles is ~14 k pages: 20–70 ms, as much as the build's own
//! work. Backed by 2 MiB transparent huge pages, the same memory takes ~30 faults.
//!
//! [`advise_huge_pages`] asks for them with `madvise(MADV_HUGEPAGE)` on the 2 MiB-aligned
//! part of an allocation, before its pages are touched. It is a hint, as with THP set to
//! `always` (the kernel's default in several distributions): with THP `never` it does
//! nothing, with `madvise` (the Debian and Ubuntu default) it makes these arrays behave as
//! under `always`. Only memory the build fills completely is advised, so no huge page is
//! wasted on untouched room; a kernel short of free 2 MiB blocks falls back to 4 KiB pages
//! (after compacting memory, if `defrag` says so).

/// Asks Linux to back the whole 2 MiB-aligned pages within `v`'s allocation (its capacity)
/// with transparent huge pages. Call it before the memory is first written: pages already
/// faulted in stay 4 KiB until `khugepaged` merges them. Allocations under 4 MiB may hold no
/// aligned huge page and are left alone; off Linux this does nothing.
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
/// (for arrays filled by pushes, whose length is known or estimated up front).
pub fn with_huge_capacity<T>(n: usize) -> Vec<T> {
    let mut v = Vec::with_capacity(n);
    advise_huge_pages(&mut v);
    v
}

/// `n` zeroed `u32`s, with [`advise_huge_pages`] applied: a fresh allocation (`calloc`) is
/// advised before its first write; memory the allocator reuses is zeroed first and merely
/// marked.
pub(crate) fn zeroed_u32(n: usize) -> Vec<u32> {
    let mut v = vec![0u32; n];
    advise_huge_pages(&mut v);
    v
}

#[cfg(test)]
mod tests {
    use super::{advise_huge_pages, with_huge_capacity, zeroed_u32};

    #[test]
    fn advice_changes_no_value() {
        for n in [0, 1, 1000, 3 << 20] {
            let v = zeroed_u32(n);
            assert_eq!(v.len(), n);
            assert!(v.iter().all(|&x| x == 0));
        }
        let mut w: Vec<u64> = (0..(1u64 << 20)).collect();
        advise_huge_pages(&mut w);
        assert!(w.iter().enumerate().all(|(i, &x)| x == i as u64));
        let mut pushed = with_huge_capacity::<[f64; 3]>(1 << 18);
        assert!(pushed.is_empty() && pushed.capacity() >= 1 << 18);
        pushed.extend((0..1 << 18).map(|i| [f64::from(i); 3]));
        assert_eq!(pushed[12345], [12345.0; 3]);
        let mut empty: Vec<u8> = Vec::new();
        advise_huge_pages(&mut empty);
        let mut zst = vec![(); 1 << 30];
        advise_huge_pages(&mut zst);
    }
}
