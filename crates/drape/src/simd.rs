//! Runs kernels compiled for the widest vector unit the processor has.
//!
//! The kernels are plain loops over fixed-size lane arrays that the compiler
//! vectorises. [`multiversion!`] makes copies of a kernel compiled with
//! AVX-512F and with AVX2 enabled and picks one at run time, so the kernel
//! uses 16 or 8 lanes per instruction where it can. The kernels use only IEEE
//! add, sub, mul, div and sqrt and fuse nothing, so every copy gives the same bits.

/// `multiversion!(fn name<G: Bound>(args) -> R => body)` defines `name`,
/// which calls the `#[inline(always)]` function `body` through a copy
/// compiled for AVX-512F or AVX2 when the processor has it.
macro_rules! multiversion {
    ($(#[$m:meta])* $vis:vis fn $name:ident $(<$($g:ident: $b:path),*>)? ($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)? => $body:ident) => {
        $(#[$m])*
        $vis fn $name $(<$($g: $b),*>)? ($($arg: $ty),*) $(-> $ret)? {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx512f")]
                fn wide $(<$($g: $b),*>)? ($($arg: $ty),*) $(-> $ret)? {
                    $body($($arg),*)
                }
                #[target_feature(enable = "avx2")]
                fn mid $(<$($g: $b),*>)? ($($arg: $ty),*) $(-> $ret)? {
                    $body($($arg),*)
                }
                if std::arch::is_x86_feature_detected!("avx512f") {
                    // SAFETY: the processor supports AVX-512F, checked just above.
                    return unsafe { wide($($arg),*) };
                }
                if std::arch::is_x86_feature_detected!("avx2") {
                    // SAFETY: the processor supports AVX2, checked just above.
                    return unsafe { mid($($arg),*) };
                }
            }
            $body($($arg),*)
        }
    };
}

pub(crate) use multiversion;
