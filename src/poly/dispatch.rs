//! Run-time CPU feature dispatch for the solvers' hot paths.
//!
//! The default x86-64 target has neither FMA nor AVX: `f64::mul_add` would
//! be a libm call and `Yuksel`'s four-lane evaluations would not exist.
//! Each solver therefore writes its body once, generic over a
//! `const bool` ("compiled with the features"), and [`cpu_dispatch!`]
//! declares the entry point that runs the body compiled with the given
//! target features (`true`) when the CPU has all of them — checked per
//! call by std's cached detection — and the portable build (`false`)
//! otherwise. Results are bit-identical:
//! Rust never contracts `a * b + c` on its own, so FMA appears only where
//! the code asks for it.

/// `cpu_dispatch! { $(#[attr])* vis fn name(args) -> Ret = body["feature", ...]; }`
/// declares `name` as described in the [module docs](self); `body` is a
/// function generic over a `const bool` with the same arguments.
/// `= body<3>["feature"]` passes leading const arguments first
/// (`body::<3, true>`), so one generic body serves several entry points. (The
/// features are `tt`s: `is_x86_feature_detected!` matches the literal
/// tokens, which a `literal` fragment would hide.)
macro_rules! cpu_dispatch {
    (
        $(#[$meta:meta])*
        $vis:vis fn $name:ident($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)? = $body:ident $(<$($generic:literal),+>)? [$($feature:tt),+];
    ) => {
        $(#[$meta])*
        $vis fn $name($($arg: $ty),*) $(-> $ret)? {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature($(enable = $feature),+)]
                unsafe fn with_features($($arg: $ty),*) $(-> $ret)? {
                    $body::<$($($generic,)+)? true>($($arg),*)
                }
                if $(std::arch::is_x86_feature_detected!($feature))&&+ {
                    // SAFETY: the CPU has every feature `with_features`
                    // enables, checked just above.
                    return unsafe { with_features($($arg),*) };
                }
            }
            // Out of line, so that the entry point stays a feature test
            // and a jump: inlined, the portable body's prologue (six saved
            // registers, a 1.3 KB stack frame for the quartic) would run on
            // every call, before the test.
            #[inline(never)]
            fn portable($($arg: $ty),*) $(-> $ret)? {
                $body::<$($($generic,)+)? false>($($arg),*)
            }
            portable($($arg),*)
        }
    };
}

pub(crate) use cpu_dispatch;
