//! A software prefetch hint for the build's scattered reads and writes, whose addresses are
//! known a few iterations before they are needed.

/// Asks the CPU to start loading the cache line of `s[i]` (into all cache levels), so that a
/// later read or write finds it there. A hint only: it changes no value, and `i` may be out
/// of bounds (nothing is read then). A no-op off x86_64.
#[inline(always)]
pub(super) fn prefetch<T>(s: &[T], i: usize) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
        let p = s.as_ptr().wrapping_add(i).cast::<i8>();
        // SAFETY: `prefetch` has no architectural effect: it never faults, whatever the
        // address, and writes nothing; `sse` is part of the x86_64 baseline.
        #[allow(unsafe_code)]
        unsafe {
            _mm_prefetch::<_MM_HINT_T0>(p)
        };
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = (s, i);
}

#[cfg(test)]
mod tests {
    use super::prefetch;

    /// Hints addresses in a page that cannot be read (`PROT_NONE`), past the end of a slice
    /// and from an empty slice at the page's start: an implementation that read the memory
    /// at `s[i]`, in or out of bounds, would fault there (SIGSEGV ends the test binary), and
    /// one that wrote would change the slice's values. Only a true hint passes.
    #[cfg(target_os = "linux")]
    #[test]
    #[allow(unsafe_code)]
    fn any_index_is_only_a_hint() {
        // SAFETY: sysconf has no preconditions.
        let page = usize::try_from(unsafe { libc::sysconf(libc::_SC_PAGESIZE) }).unwrap();
        // SAFETY: a fresh private anonymous mapping of two pages, owned by this test.
        let base = unsafe {
            libc::mmap(
                std::ptr::null_mut(),
                2 * page,
                libc::PROT_READ | libc::PROT_WRITE,
                libc::MAP_PRIVATE | libc::MAP_ANONYMOUS,
                -1,
                0,
            )
        };
        assert_ne!(base, libc::MAP_FAILED, "mmap");
        let guard = base.cast::<u8>().wrapping_add(page).cast::<libc::c_void>();
        // SAFETY: the second page of the mapping above.
        assert_eq!(
            unsafe { libc::mprotect(guard, page, libc::PROT_NONE) },
            0,
            "mprotect"
        );
        let n = page / size_of::<u32>();
        // SAFETY: the first page is readable and writable, `n` u32s long, aligned, and only
        // this slice refers to it until the munmap below.
        let s = unsafe { std::slice::from_raw_parts_mut(base.cast::<u32>(), n) };
        s.fill(7);
        for i in [0, n - 1, n, n + n / 2, 2 * n - 1, 1 << 40, usize::MAX] {
            prefetch(s, i);
        }
        // SAFETY: an empty slice needs only an aligned, non-null pointer.
        let empty = unsafe { std::slice::from_raw_parts(guard.cast::<u64>(), 0) };
        for i in 0..page / size_of::<u64>() {
            prefetch(empty, i);
        }
        assert!(s.iter().all(|&x| x == 7));
        // SAFETY: the mapping made above; `s` and `empty` are not used after this.
        assert_eq!(unsafe { libc::munmap(base, 2 * page) }, 0, "munmap");
    }
}
