use rockcut::scene::bts::run_bts;
use rockcut::scene::ucs::{UcsParams, run_ucs};
use rockcut::specimen::{GenerationParams, Shape, Specimen};
fn main() {
    let m = rockcut::Material::load("idaho-basalt").unwrap();
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|s| s.parse().unwrap())
        .collect();
    let (w, h) = (
        args.first().copied().unwrap_or(0.02),
        args.get(1).copied().unwrap_or(0.04),
    );
    let mut p = GenerationParams::new(
        Shape::Rectangle {
            width_m: w,
            height_m: h,
        },
        1,
    );
    p.threads = 2;
    let t = std::time::Instant::now();
    let s = Specimen::generate(&m, &p).unwrap();
    println!("gen n={} {:?}", s.len(), t.elapsed());
    let mut params = UcsParams::default();
    params.sim.threads = 2;
    if let Ok(f) = std::env::var("SF") {
        params.sim.safety_factor = f.parse().unwrap();
    }
    let t = std::time::Instant::now();
    let (r, _) = run_ucs(&m, &s, &params, &mut |q| {
        if std::env::var("PTS").is_ok() {
            println!(
                "{:.5e} {:.4e} {:.4e} {} {:.3e}",
                q.axial_strain,
                q.axial_stress_pa,
                q.lateral_strain,
                q.broken_bonds,
                q.energy_balance_error
            )
        }
    })
    .unwrap();
    println!(
        "UCS n={} sc={:.3e} E={:.3e} Es={:.3e} nut={:.3} nu={:.3} peak_strain={:.4} tens={} shear={} toughness={:?} err={:.2e} steps={} dt={:.3e} {:?}",
        r.particles,
        r.peak_stress_pa,
        r.youngs_modulus_pa,
        r.secant_modulus_pa,
        r.tangent_poisson_ratio,
        r.poisson_ratio,
        r.peak_strain,
        r.broken_tension,
        r.broken_shear,
        r.toughness,
        r.energy_balance_error,
        r.steps,
        r.timestep_s,
        t.elapsed()
    );
    println!("ledger {:?}", r.energy);
    let mut pd = GenerationParams::new(Shape::Disk { diameter_m: w }, 1);
    pd.threads = 2;
    let sd = Specimen::generate(&m, &pd).unwrap();
    let t = std::time::Instant::now();
    params.stop_fraction_of_peak = std::env::var("BSTOP")
        .map(|s| s.parse().unwrap())
        .unwrap_or(0.7);
    let (b, _) = run_bts(
        &m,
        &sd,
        &params,
        (r.youngs_modulus_pa, r.poisson_ratio),
        &mut |q| {
            if std::env::var("BPTS").is_ok() {
                println!(
                    "B {:.4e} {:.4e} {}",
                    q.displacement_m, q.indirect_tensile_stress_pa, q.broken_bonds
                )
            }
        },
    )
    .unwrap();
    println!(
        "BTS n={} st={:.3e} tens={} shear={} toughness={:?} err={:.2e} steps={} {:?}",
        b.particles,
        b.tensile_strength_pa,
        b.broken_tension,
        b.broken_shear,
        b.toughness,
        b.energy_balance_error,
        b.steps,
        t.elapsed()
    );
}
