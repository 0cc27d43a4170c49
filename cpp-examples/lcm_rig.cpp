// The LCM rig of lcm_rig.c in C++17 with the RAII wrapper: two passes at the scene's spacing,
// each along the Eq. 5-6 profile sampled at `advances` points; then a save/restore check.
//
// usage: lcm_rig_cpp [scene.toml|scene.json] [advances-per-pass]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

#include "rockcut.hpp"

int main(int argc, char **argv) try {
  const long advances = argc > 2 ? std::strtol(argv[2], nullptr, 10) : 200;
  if (advances < 1 || advances > 1000000) {
    std::cerr << "lcm_rig_cpp: advances-per-pass must be 1 to 1000000\n";
    return 2;
  }
  auto sim = [&] {
    if (argc < 2) return rockcut::Simulation(rockcut::default_scene());
    std::ifstream file(argv[1]);
    if (!file) throw std::runtime_error(std::string("cannot read ") + argv[1]);
    std::stringstream text;
    text << file.rdbuf();
    return rockcut::Simulation::from_text(text.str());
  }();
  const rockcut_plan plan = sim.plan();
  std::printf("rockcut %s: passes at %.4f m and %.4f m, p = %.4f m, %ld advances per pass\n",
              rockcut_version_string(), plan.pass_x_m[0], plan.pass_x_m[1], plan.penetration_m,
              advances);
  for (int pass = 0; pass < 2; ++pass) {
    const double h = plan.pass_duration_s / static_cast<double>(advances);
    const double energy_before = sim.outputs().energy_j;
    double peak = 0.0;
    sim.set_lateral_position(plan.pass_x_m[pass]);
    for (long k = 1; k <= advances; ++k) {
      sim.advance(h, sim.pass_depth(static_cast<double>(k) * h));
      peak = std::max(peak, sim.outputs().mean_normal_force_n);
    }
    std::printf("pass %d at x = %.4f m: energy %.6g J, peak normal force %.6g N, %zu curve points\n",
                pass + 1, plan.pass_x_m[pass], sim.outputs().energy_j - energy_before, peak,
                sim.curve(static_cast<std::uint32_t>(pass)).size());
  }
  sim.end_pass();
  const rockcut_outputs out = sim.outputs();
  if (out.has_main_chip) {
    std::printf("main chip %.4g m², all chips %.4g m², specific energy %.4g J/m³\n",
                out.main_chip_area_m2, out.chip_area_m2, out.specific_energy_j_per_m3);
  } else {
    std::printf("isolated chipping (groove): chips %.4g m², no specific energy\n", out.chip_area_m2);
  }
  std::printf("result energy_j=%.17g normal_force_n=%.17g chip_area_m2=%.17g "
              "specific_energy_j_per_m3=%.17g broken_bonds=%llu steps=%llu has_main_chip=%d\n",
              out.energy_j, out.mean_normal_force_n, out.chip_area_m2,
              out.specific_energy_j_per_m3, static_cast<unsigned long long>(out.broken_bonds),
              static_cast<unsigned long long>(out.steps), out.has_main_chip);

  // The saved state restores to the same outputs.
  const auto restored = rockcut::Simulation::restore(sim.save(), 2).outputs();
  if (restored.energy_j != out.energy_j || restored.steps != out.steps) {
    std::cerr << "lcm_rig_cpp: restored state differs\n";
    return 1;
  }
  return 0;
} catch (const rockcut::Error &e) {
  std::cerr << "lcm_rig_cpp: status " << static_cast<int>(e.status()) << ": " << e.what() << "\n";
  return 1;
} catch (const std::exception &e) {
  std::cerr << "lcm_rig_cpp: " << e.what() << "\n";
  return 1;
}
