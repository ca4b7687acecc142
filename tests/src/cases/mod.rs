//! The registered regression cases. Add a case with ONE line in the `register!` list below:
//! `module_name::TypeName,` for a file `tests/src/cases/module_name.rs` whose type implements
//! [`RegressionCase`]; its parameters go in `data/cases/<name>.ron`, its references in
//! `data/cases/<name>.reference.ron`.

use crate::regress::RegressionCase;

/// Helpers shared by the jet-force cases (not a case).
mod jet_force;

/// Declares each case module and lists its case type in [`all`].
macro_rules! register {
    ($($module:ident :: $case:ident),* $(,)?) => {
        $(pub mod $module;)*

        /// Every registered case, in registration order.
        pub fn all() -> Vec<Box<dyn RegressionCase>> {
            vec![$(Box::new($module::$case)),*]
        }
    };
}

register! {
    kernel_normalisation::KernelNormalisation,
    couple_jet_plate::CoupleJetPlate,
    couple_settling::CoupleSettling,
    couple_jet_grains_plate::CoupleJetGrainsPlate,
    couple_cup::CoupleCup,
    couple_bucket::CoupleBucket,
    couple_resolved::CoupleResolved,
    pelton::Pelton,
    sph_hydrostatic::SphHydrostatic,
    sph_dam_break::SphDamBreak,
    sph_poiseuille::SphPoiseuille,
    sph_jet_plate::SphJetPlate,
    sph_spheric2::SphSpheric2,
    sph_spheric2_fine::SphSpheric2Fine,
}

/// The registered case called `name`.
pub fn by_name(name: &str) -> Option<Box<dyn RegressionCase>> {
    all().into_iter().find(|case| case.name() == name)
}
