use rockcut::specimen::{GenerationParams, Shape, Specimen};
fn main() {
    let m = rockcut::Material::load("idaho-basalt").unwrap();
    let w: f64 = std::env::args()
        .nth(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(0.01);
    let h: f64 = std::env::args()
        .nth(2)
        .map(|s| s.parse().unwrap())
        .unwrap_or(0.02);
    let t = std::time::Instant::now();
    let mut p = GenerationParams::new(
        Shape::Rectangle {
            width_m: w,
            height_m: h,
        },
        1,
    );
    p.threads = 2;
    let s = Specimen::generate(&m, &p).unwrap();
    println!(
        "n={} bonds={} porosity={:.4} time={:?}",
        s.len(),
        s.bonds.len(),
        s.porosity,
        t.elapsed()
    );
    s.save(std::path::Path::new("/tmp/spec.json")).unwrap();
}
