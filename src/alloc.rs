//! The allocator of the binary and the bench binaries: mimalloc, asked through its plain entry
//! points where the layout allows.
//!
//! The `mimalloc` crate's `MiMalloc` passes every allocation to `mi_malloc_aligned(size, align)`.
//! mimalloc 3 serves that from a small page's free list only when the list's head happens to
//! be aligned and the list is not empty; otherwise it takes its generic aligned path
//! (`mi_theap_malloc_zero_aligned_at_generic`), 154–176 instructions an allocation in the
//! allocate-and-free pattern of a sweep's variant (callgrind, the rating bench). Rust's
//! allocations are nearly all aligned to 8 bytes or less (`f64`, `usize`, `String`), and every
//! mimalloc block is aligned to at least a word (8 bytes: `MI_INTPTR_SIZE`, the smallest block),
//! so for those `mi_malloc` / `mi_zalloc` / `mi_realloc` give the alignment asked for. A larger
//! alignment still goes through mimalloc's aligned calls. Measured at 1b74657 (callgrind, the
//! README's per-variant method): a `rating.life_h` × `materials.sun` variant 265 316 → 261 146
//! instructions, a `planetary.target_ratio` variant 601 008 → 592 308, a whole `check
//! designs/ngw.toml` 6 072 336 → 6 016 497.
//!
//! The library never installs it; `src/main.rs` and `benches/*.rs` do, with
//! `#[global_allocator]`.

use std::alloc::{GlobalAlloc, Layout};
use std::ffi::c_void;

/// The alignment every mimalloc block has: one machine word (its smallest block is a word, and
/// every block size is a multiple of one).
const WORD_ALIGN: usize = std::mem::size_of::<usize>();

/// mimalloc, by `mi_malloc` for layouts aligned to a word or less and by `mi_malloc_aligned`
/// for the rest.
pub struct Allocator;

// SAFETY: each call forwards to the mimalloc function of the same contract: a block of at
// least `layout.size()` bytes aligned to `layout.align()` (a word or less: every mimalloc
// block; more: the aligned call), or null on failure; `dealloc` frees with `mi_free`, which
// takes blocks from either family; `realloc` keeps the alignment by the same rule.
unsafe impl GlobalAlloc for Allocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: as above; mimalloc accepts any size.
        unsafe {
            if layout.align() <= WORD_ALIGN {
                libmimalloc_sys::mi_malloc(layout.size()) as *mut u8
            } else {
                libmimalloc_sys::mi_malloc_aligned(layout.size(), layout.align()) as *mut u8
            }
        }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        // SAFETY: as `alloc`, zeroed.
        unsafe {
            if layout.align() <= WORD_ALIGN {
                libmimalloc_sys::mi_zalloc(layout.size()) as *mut u8
            } else {
                libmimalloc_sys::mi_zalloc_aligned(layout.size(), layout.align()) as *mut u8
            }
        }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, _layout: Layout) {
        // SAFETY: `ptr` came from this allocator, so from mimalloc.
        unsafe { libmimalloc_sys::mi_free(ptr as *mut c_void) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: `ptr` came from this allocator with `layout`; the new block keeps its
        // alignment by the same rule as `alloc`.
        unsafe {
            if layout.align() <= WORD_ALIGN {
                libmimalloc_sys::mi_realloc(ptr as *mut c_void, new_size) as *mut u8
            } else {
                libmimalloc_sys::mi_realloc_aligned(ptr as *mut c_void, new_size, layout.align()) as *mut u8
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every alignment from 1 to 4 096 and sizes around each mimalloc size class give a block
    /// aligned as asked, writable whole, kept through a growing and a shrinking `realloc`, and
    /// zeroed by `alloc_zeroed` (the layouts the word rule sends either way).
    #[test]
    fn every_block_has_the_alignment_asked_for() {
        let a = Allocator;
        for shift in 0..=12 {
            let align = 1usize << shift;
            for size in [1, 7, 8, 9, 15, 16, 17, 24, 40, 48, 56, 100, 1000, 5000, 70_000] {
                let layout = Layout::from_size_align(size, align).unwrap();
                // SAFETY: a non-zero size; the block is written within its size and freed once.
                unsafe {
                    let p = a.alloc(layout);
                    assert!(!p.is_null());
                    assert_eq!(p as usize % align, 0, "size {size}, align {align}");
                    std::ptr::write_bytes(p, 0xA5, size);
                    let q = a.realloc(p, layout, size * 3);
                    assert_eq!(q as usize % align, 0, "grown: size {size}, align {align}");
                    assert!((0..size).all(|i| *q.add(i) == 0xA5), "kept: size {size}, align {align}");
                    let grown = Layout::from_size_align(size * 3, align).unwrap();
                    let r = a.realloc(q, grown, size);
                    assert_eq!(r as usize % align, 0, "shrunk: size {size}, align {align}");
                    assert!((0..size).all(|i| *r.add(i) == 0xA5));
                    a.dealloc(r, layout);
                    let z = a.alloc_zeroed(layout);
                    assert_eq!(z as usize % align, 0);
                    assert!((0..size).all(|i| *z.add(i) == 0));
                    a.dealloc(z, layout);
                }
            }
        }
    }
}
