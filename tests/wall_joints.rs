//! Walls that are the faces of one convex body (a cutter's tip and flanks) touch a grain at
//! one point: a grain at the joint of two faces is pushed as hard as a grain on one face, and
//! a grain sliding across a joint feels what it would under an unbroken face, shear included.

use rockcut::math::Vec2;
use rockcut::wall::Wall;
use rockcut::{Material, SimConfig, Simulation};

const R: f64 = 0.4e-3;
const KN: f64 = 1e10;
const KS: f64 = 4e9;
/// Below the critical step of a grain on one face, sqrt(m / kn) = 0.37 µs.
const DT: f64 = 2e-7;

fn material() -> Material {
    Material::load("idaho-basalt").unwrap()
}

/// One grain at `pos`, moved at the constant `velocity`, against `walls`.
fn grain(pos: Vec2, velocity: Vec2, walls: Vec<Wall>) -> Simulation {
    let config = SimConfig {
        damping: 0.0,
        timestep_s: Some(DT),
        ..SimConfig::default()
    };
    let mut sim = Simulation::new(&material(), vec![pos], vec![R], &[], walls, config).unwrap();
    sim.particles.fixed = vec![true];
    sim.particles.vel = vec![velocity];
    sim
}

fn face(a: Vec2, b: Vec2, friction: f64, body: Option<u32>) -> Wall {
    let w = Wall::new("face", a, b, KN, KS, friction);
    match body {
        Some(id) => w.in_convex_body(id),
        None => w,
    }
}

/// Total force of the grain on the walls after one step.
fn push(sim: &mut Simulation) -> Vec2 {
    sim.step().unwrap();
    sim.walls.iter().map(|w| w.force).sum()
}

/// A tip along y = 0 ending at the origin and a flank rising from it at 20° from the vertical:
/// the right-hand edge of a cutter, solid above.
fn edge(body: Option<u32>) -> Vec<Wall> {
    let flank = Vec2::new(20f64.to_radians().sin(), 20f64.to_radians().cos()) * 0.01;
    vec![
        face(Vec2::new(-0.01, 0.0), Vec2::zeros(), 0.0, body),
        face(Vec2::zeros(), flank, 0.0, body),
    ]
}

#[test]
fn a_grain_at_a_convex_edge_is_pushed_once() {
    // Below and right of the edge, between the faces' normals: both faces' closest point is
    // the edge itself.
    let overlap = 0.05 * R;
    let towards = Vec2::new((-55f64).to_radians().cos(), (-55f64).to_radians().sin());
    let pos = towards * (R - overlap);
    let expected = -towards * KN * overlap;
    let body = push(&mut grain(pos, Vec2::zeros(), edge(Some(0))));
    assert!(
        (body - expected).norm() < 1e-6 * expected.norm(),
        "{body:?}"
    );
    // Two walls on their own push it twice: the error the convex body removes.
    let apart = push(&mut grain(pos, Vec2::zeros(), edge(None)));
    assert!(
        (apart - 2.0 * expected).norm() < 1e-6 * expected.norm(),
        "{apart:?}"
    );
}

#[test]
fn a_grain_under_the_tip_near_the_edge_is_pushed_by_the_tip_alone() {
    // Under the tip, 0.3 R short of the edge and 0.1 R into it: the edge point of the flank
    // is 0.95 R away, so a flank on its own also pushes, sideways.
    let pos = Vec2::new(-0.3 * R, -0.9 * R);
    let body = push(&mut grain(pos, Vec2::zeros(), edge(Some(0))));
    let expected = KN * 0.1 * R;
    assert!((body.y - expected).abs() < 1e-6 * expected, "{body:?}");
    assert!(body.x.abs() < 1e-9 * expected, "{body:?}");
    let apart = push(&mut grain(pos, Vec2::zeros(), edge(None)));
    assert!(apart.x.abs() > 0.01 * expected, "{apart:?}");
}

#[test]
fn sliding_across_a_joint_feels_an_unbroken_face_with_its_shear() {
    // A grain pressed 0.2 R into a floor and dragged 1.6 R along it with friction, across
    // the joint of a floor split in two at x = 0; it starts out of reach of the second half.
    // The shear force grows every step (it stays below the slip limit), so a joint that
    // dropped the shear history, when the second half comes in reach or takes over, would show.
    let start = Vec2::new(-1.5 * R, 0.8 * R);
    let drag = Vec2::new(0.5, 0.0);
    let floor = |body: Option<u32>| {
        vec![
            face(Vec2::new(0.01, 0.0), Vec2::zeros(), 10.0, body),
            face(Vec2::zeros(), Vec2::new(-0.01, 0.0), 10.0, body),
        ]
    };
    let whole = vec![face(
        Vec2::new(0.01, 0.0),
        Vec2::new(-0.01, 0.0),
        10.0,
        None,
    )];
    let mut reference = grain(start, drag, whole);
    let mut split = grain(start, drag, floor(Some(0)));
    let mut apart = grain(start, drag, floor(None));
    let steps = (1.6 * R / (drag.x * DT)) as usize;
    let (mut worst_split, mut worst_apart, mut last) = (0.0f64, 0.0f64, Vec2::zeros());
    for _ in 0..steps {
        let f = push(&mut reference);
        worst_split = worst_split.max((push(&mut split) - f).norm() / f.norm());
        worst_apart = worst_apart.max((push(&mut apart) - f).norm() / f.norm());
        last = f;
    }
    assert!(
        split.particles.pos[0].x > 0.09 * R,
        "the grain crossed the joint"
    );
    assert!(
        last.x.abs() > 0.0 && last.x.abs() < 10.0 * last.y.abs(),
        "shear below the slip limit: {last:?}"
    );
    assert!(worst_split < 1e-9, "split face differs by {worst_split:e}");
    assert!(worst_apart > 0.5, "two walls on their own: {worst_apart:e}");
}

#[test]
fn a_grain_that_leaves_a_body_comes_back_without_its_shear() {
    // Dragged across the joint of a split floor (the shear builds up in both faces), lifted
    // clear, moved over the joint and set down without sliding (the first face pushes, by the
    // tie rule, and builds no shear), then moved onto the second face and slid: that face must
    // push as a fresh floor does, with no shear left from before the lift. Every move stays
    // within the Verlet skin of both faces, so neither contact is dropped and made anew.
    let floor = || {
        vec![
            face(Vec2::new(0.01, 0.0), Vec2::zeros(), 10.0, Some(0)),
            face(Vec2::zeros(), Vec2::new(-0.01, 0.0), 10.0, Some(0)),
        ]
    };
    let mut sim = grain(Vec2::new(-0.5 * R, 0.8 * R), Vec2::new(0.5, 0.0), floor());
    for _ in 0..(R / (0.5 * DT)) as usize {
        push(&mut sim);
    }
    let dragged = push(&mut sim);
    assert!(dragged.x.abs() > 0.1 * dragged.y.abs(), "{dragged:?}");
    // Moves the grain at `velocity` for `distance`; the force at the end.
    let travel = |sim: &mut Simulation, velocity: Vec2, distance: f64| {
        sim.particles.vel[0] = velocity;
        let mut f = Vec2::zeros();
        for _ in 0..(distance / (velocity.norm() * DT)) as usize {
            f = push(sim);
        }
        f
    };
    assert_eq!(
        travel(&mut sim, Vec2::new(0.0, 1.0), 0.25 * R),
        Vec2::zeros()
    );
    sim.particles.pos[0].x = 0.0;
    let mut fresh = grain(sim.particles.pos[0], Vec2::zeros(), floor());
    let [back, new] = [&mut sim, &mut fresh].map(|s| {
        travel(s, Vec2::new(0.0, -1.0), 0.15 * R);
        // A hair over the second face, with no step of sliding on the first one in between
        // (that would give both faces a fresh shear and hide a stale one).
        s.particles.pos[0].x = -0.01 * R;
        travel(s, Vec2::new(-1.0, 0.0), 0.05 * R)
    });
    assert!(new.x != 0.0 && new.y < 0.0, "pressed and sheared: {new:?}");
    assert!(
        (back - new).norm() < 1e-12 * new.norm(),
        "{back:?} against a fresh grain's {new:?}"
    );
}

#[test]
fn a_body_counts_once_in_the_stable_time_step() {
    // Under the tip near the edge, both faces are candidates: the body is as stiff as the tip
    // alone; two walls on their own both count.
    let at = |walls| {
        let mut sim = grain(Vec2::new(-0.3 * R, -0.9 * R), Vec2::zeros(), walls);
        sim.refresh_contacts();
        sim.critical_timestep()
    };
    let tip = vec![face(Vec2::new(-0.01, 0.0), Vec2::zeros(), 0.0, None)];
    let (body, alone, apart) = (at(edge(Some(0))), at(tip), at(edge(None)));
    assert_eq!(body, alone);
    assert!(apart < 0.99 * body, "{apart} {body}");
}
