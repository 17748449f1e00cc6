//! Fabric presets: density, membrane, shear and bend moduli of real cloth.
//!
//! Moduli are the 2-D ones of [`Stiffness::Modulus`] [N/m]. Measurements of
//! woven and knit fabric (Wang, Ramamoorthi & O'Brien 2011, "Data-driven
//! elastic models for cloth", whose ArcSim data give small-strain membrane
//! moduli of 4e2–4e3 N/m for wovens and 3e1–1e2 N/m for knits; Kawabata
//! KES-F tensile tests of denim, about 9e3 N/m secant at 5 % strain) are
//! of the fabric at its first, crimp-straightening strain; it stiffens
//! several-fold beyond it (ArcSim's rows at 17 % strain are 2–10× stiffer).
//! The presets take about twice the stiffest small-strain figure of their
//! kind, so that a hanging or draped cloth stretches a few percent, as
//! fabric does, rather than tens. Bend springs resist the shortening of a
//! chord across two edges, which is quartic in the fold angle and so has
//! no exact bending rigidity: their modulus in N/m is the fabric's bending
//! rigidity in µN·m (KES-F B: about 15 for shirting cotton, 14–23 measured
//! for denim, taken at 40 for a stiff twill; 5–12 for knits; a few for
//! silk), which keeps the fabrics' ratios; the library's default, 20, lies
//! between cotton and denim. Sources and ranges: `scenes/README.md`.

use super::spec::{Damping, MassSpec, Stiffness, StiffnessSet};

/// A fabric: what a cloth is made of.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// The name scenes use.
    pub name: &'static str,
    /// Mass per unit area [kg/m²].
    pub density: f32,
    /// Membrane, shear and bend moduli [N/m].
    pub stiffness: StiffnessSet,
    /// Dashpot ratios (dimensionless).
    pub damping: Damping,
}

const fn fabric(name: &'static str, density: f32, membrane: f32, shear: f32, bend: f32) -> Material {
    Material {
        name,
        density,
        stiffness: StiffnessSet { structural: Stiffness::Modulus(membrane), shear: Stiffness::Modulus(shear), bend: Stiffness::Modulus(bend) },
        // The library's default ratio: no fabric damping was measured.
        damping: Damping { structural: 0.1, shear: 0.1, bend: 0.1 },
    }
}

impl Material {
    /// Shirting cotton, plain weave: 150 g/m², membrane 8e3 N/m, shear 100 N/m.
    pub const COTTON: Material = fabric("cotton", 0.15, 8e3, 100.0, 15.0);
    /// Light silk (habutai, about 16 momme): 70 g/m², membrane 2e3 N/m, very low shear and bending.
    pub const SILK: Material = fabric("silk", 0.07, 2e3, 20.0, 3.0);
    /// Denim, twill (ArcSim's measured 11 oz denim weighs 324 g/m²): membrane 2e4 N/m (the stiffest preset), stiff to fold.
    pub const DENIM: Material = fabric("denim", 0.32, 2e4, 150.0, 40.0);
    /// Cotton knit (ArcSim's measured interlock, 187 g/m²): stretchy (membrane 300 N/m), soft to fold.
    pub const JERSEY: Material = fabric("jersey", 0.19, 300.0, 40.0, 5.0);

    /// Every preset, in the order messages list them.
    pub const ALL: [Material; 4] = [Material::COTTON, Material::SILK, Material::DENIM, Material::JERSEY];

    /// The preset called `name`.
    pub fn parse(name: &str) -> Option<Material> {
        Material::ALL.into_iter().find(|m| m.name == name)
    }

    /// The presets' names, comma-separated, for messages.
    pub fn names() -> String {
        Material::ALL.map(|m| m.name).join(", ")
    }

    /// Its mass as a [`MassSpec`].
    pub fn mass(&self) -> MassSpec {
        MassSpec::AreaDensity(self.density)
    }
}
