//! Texel buffers on 2 MiB pages.
//!
//! A lookup into a texture larger than the caches misses them whatever it reads (neighbouring
//! camera rays land tens of texels apart), and on 4 KiB pages it misses the TLB too: an 8k² RGB
//! texture spans 50 000 pages, and each miss walks the page table, which misses the caches in
//! turn. On Linux, whose transparent huge pages are often given only to memory that asks
//! (`/sys/kernel/mm/transparent_hugepage/enabled` = `madvise`), a large buffer is copied into
//! memory that asks for them, so that the same texture spans 100 pages. Elsewhere, or when the
//! kernel declines, the buffer is the same values on ordinary pages: only the speed differs.

/// Buffers smaller than this stay where they are: they span few huge pages' worth of TLB
/// entries, and copying them would be all cost.
const MIN_BYTES: usize = 8 << 20;

/// The size of a transparent huge page on x86-64 and most aarch64 kernels.
#[cfg(target_os = "linux")]
const HUGE_PAGE: usize = 2 << 20;

/// `values` as a boxed slice, on huge pages where the kernel grants them (see the module).
pub(super) fn on_huge_pages<T: Copy>(values: Vec<T>) -> Box<[T]> {
    let bytes = std::mem::size_of_val(values.as_slice());
    if bytes < MIN_BYTES {
        return values.into_boxed_slice();
    }
    let mut moved = Vec::with_capacity(values.len());
    advise_huge_pages(moved.as_mut_ptr() as usize, bytes);
    // Written after the advice, so that the pages are faulted in as huge ones.
    moved.extend_from_slice(&values);
    moved.into_boxed_slice()
}

/// Asks the kernel to back the whole 2 MiB pages within `[start, start + bytes)` with huge
/// pages. Advice only: a refusal changes nothing but speed, so its result is not checked.
#[cfg(target_os = "linux")]
fn advise_huge_pages(start: usize, bytes: usize) {
    let first = start.next_multiple_of(HUGE_PAGE);
    let end = (start + bytes) / HUGE_PAGE * HUGE_PAGE;
    if end > first {
        // SAFETY: madvise only advises on how the range is backed; the range lies within the
        // allocation just made (rounded inwards to whole huge pages), and MADV_HUGEPAGE
        // neither frees nor changes its contents.
        unsafe {
            libc::madvise(first as *mut libc::c_void, end - first, libc::MADV_HUGEPAGE);
        }
    }
}

#[cfg(not(target_os = "linux"))]
fn advise_huge_pages(_start: usize, _bytes: usize) {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_large_buffer_keeps_its_values_and_a_small_one_its_allocation() {
        let large: Vec<u8> = (0..MIN_BYTES + 12345)
            .map(|i| (i * 7 % 251) as u8)
            .collect();
        let moved = on_huge_pages(large.clone());
        assert_eq!(&moved[..], &large[..]);
        let small: Vec<f32> = (0..1000).map(|i| i as f32 * 0.5).collect();
        let pointer = small.as_ptr();
        let kept = on_huge_pages(small);
        assert_eq!(kept.as_ptr(), pointer, "a small buffer is not copied");
        assert_eq!(kept[999], 499.5);
    }
}
