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

    #[test]
    fn any_index_is_only_a_hint() {
        let v = vec![7u32; 1000];
        for i in [0, 999, 1000, 1 << 40, usize::MAX] {
            prefetch(&v, i);
        }
        prefetch::<u64>(&[], 3);
        assert!(v.iter().all(|&x| x == 7));
    }
}
