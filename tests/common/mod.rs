//! Helpers shared by the integration tests.

/// Deterministic pseudo-random numbers in [-1, 1) (64-bit LCG, top 53 bits).
#[allow(dead_code)]
pub struct Lcg(pub u64);

#[allow(dead_code)]
impl Lcg {
    pub fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        let unit = (self.0 >> 11) as f64 / (1u64 << 53) as f64;
        2.0 * unit - 1.0
    }
}

/// Idaho basalt with grains 2.5× larger and bond strengths scaled with them (strengths go as
/// Tn / D̄), so an 8 × 3.5 cm block has about 750 disks.
#[allow(dead_code)]
pub fn coarse_basalt() -> rockcut::Material {
    let mut m = rockcut::Material::load("idaho-basalt").unwrap();
    m.radius_min_m *= 2.5;
    m.radius_max_m *= 2.5;
    m.bond_normal_strength_n_per_m *= 2.5;
    m.bond_shear_strength_n_per_m *= 2.5;
    m
}

/// An 8 × 3.5 cm block of `coarse_basalt`, generated once per test binary.
#[allow(dead_code)]
pub fn coarse_block() -> &'static rockcut::specimen::Specimen {
    use rockcut::specimen::{GenerationParams, Shape, Specimen};
    static BLOCK: std::sync::OnceLock<Specimen> = std::sync::OnceLock::new();
    BLOCK.get_or_init(|| {
        let shape = Shape::Rectangle {
            width_m: 0.08,
            height_m: 0.035,
        };
        Specimen::generate(&coarse_basalt(), &GenerationParams::new(shape, 3)).unwrap()
    })
}
