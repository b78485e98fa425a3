//! Runtime CPU dispatch of the small dense kernels (LU, triangular solves, the
//! Hessenberg QR, the real-times-complex products) to a copy compiled for AVX2 + FMA.
//!
//! The default build targets baseline x86-64 (SSE2: two `f64` a vector); the kernels'
//! row updates and the four partial sums of their dot products are independent lanes
//! that LLVM packs four to a vector when it may use AVX2. The wide copy is the same
//! Rust source (the kernel's body is `#[inline(always)]` and instantiated twice), and
//! Rust never lets LLVM contract `a * b + c` into a fused multiply-add or reassociate
//! a floating-point sum, so both copies perform the same IEEE operations in the same
//! order: the results are identical to the last bit (compared on the CLI's outputs,
//! see the commit). `fma` is enabled only because every AVX2 CPU has it; no
//! `mul_add` is written.

/// Whether this CPU has AVX2 and FMA (`std` caches the answer after the first call).
#[cfg(target_arch = "x86_64")]
#[inline]
pub(super) fn avx2() -> bool {
    std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
}

/// `fn $name(args) -> ret` that calls the `#[inline(always)]` kernel `$body` through a
/// copy compiled with `#[target_feature(enable = "avx2,fma")]` when [`avx2`] says the
/// CPU has those, and through the baseline copy otherwise.
macro_rules! dispatch {
    ($(#[$doc:meta])* $vis:vis fn $name:ident($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)? => $body:path) => {
        $(#[$doc])*
        $vis fn $name($($arg: $ty),*) $(-> $ret)? {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx2,fma")]
                fn wide($($arg: $ty),*) $(-> $ret)? {
                    $body($($arg),*)
                }
                if $crate::methods::chebyshev::wide::avx2() {
                    // SAFETY: the CPU has the features `wide` was compiled for (checked
                    // at run time just above).
                    return unsafe { wide($($arg),*) };
                }
            }
            $body($($arg),*)
        }
    };
}

pub(super) use dispatch;
