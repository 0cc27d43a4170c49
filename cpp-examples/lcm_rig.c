/* An LCM rig in C: two sequential disc-cutter passes at the scene's spacing, each driven along
 * the scene's Eq. 5-6 depth profile sampled at `advances` communication points, as a machine
 * model would drive rockcut. Prints the force, energy, chip area and specific energy.
 *
 * usage: lcm_rig [scene.toml|scene.json] [advances-per-pass]
 * Without a scene file it runs the built-in default scene (about 6,000 disks: a few minutes). */
#include <stdio.h>
#include <stdlib.h>

#include "rockcut.h"

static int fail(const char *what, rockcut_status status) {
  fprintf(stderr, "lcm_rig: %s failed (status %d): %s\n", what, (int)status, rockcut_last_error());
  return 1;
}

#define CHECK(call)                                                                                \
  do {                                                                                             \
    rockcut_status status_ = (call);                                                               \
    if (status_ != ROCKCUT_OK) {                                                                   \
      code = fail(#call, status_);                                                                 \
      goto done;                                                                                   \
    }                                                                                              \
  } while (0)

/* The whole file as a NUL-terminated string (caller frees), or NULL. */
static char *read_text(const char *path) {
  FILE *f = fopen(path, "rb");
  char *text = NULL;
  long size;
  if (!f) return NULL;
  if (fseek(f, 0, SEEK_END) == 0 && (size = ftell(f)) >= 0 && fseek(f, 0, SEEK_SET) == 0) {
    text = malloc((size_t)size + 1);
    if (text && fread(text, 1, (size_t)size, f) == (size_t)size) {
      text[size] = '\0';
    } else {
      free(text);
      text = NULL;
    }
  }
  fclose(f);
  return text;
}

int main(int argc, char **argv) {
  int code = 0;
  char *text = NULL;
  rockcut_sim *sim = NULL;
  rockcut_scene scene;
  rockcut_plan plan;
  rockcut_outputs out;
  uint32_t major, minor, patch;
  long advances = argc > 2 ? strtol(argv[2], NULL, 10) : 200;
  int pass;
  long k;

  CHECK(rockcut_version(&major, &minor, &patch));
  if (major != ROCKCUT_VERSION_MAJOR) {
    fprintf(stderr, "lcm_rig: built against rockcut %d.x, loaded %u.x\n", ROCKCUT_VERSION_MAJOR,
            major);
    return 1;
  }
  if (advances < 1 || advances > 1000000) {
    fprintf(stderr, "lcm_rig: advances-per-pass must be 1 to 1000000, got %s\n", argv[2]);
    return 2;
  }
  if (argc > 1) {
    text = read_text(argv[1]);
    if (!text) {
      fprintf(stderr, "lcm_rig: cannot read %s\n", argv[1]);
      return 2;
    }
    CHECK(rockcut_sim_new_from_text(text, &sim));
  } else {
    CHECK(rockcut_scene_default(&scene));
    CHECK(rockcut_sim_new(&scene, &sim));
  }
  CHECK(rockcut_sim_plan(sim, &plan));
  printf("rockcut %s: passes at %.4f m and %.4f m, p = %.4f m, %ld advances per pass\n",
         rockcut_version_string(), plan.pass_x_m[0], plan.pass_x_m[1], plan.penetration_m,
         advances);

  for (pass = 0; pass < 2; ++pass) {
    double h = plan.pass_duration_s / (double)advances;
    double peak = 0.0, energy_before;
    CHECK(rockcut_sim_outputs(sim, &out));
    energy_before = out.energy_j;
    CHECK(rockcut_sim_set_lateral_position(sim, plan.pass_x_m[pass]));
    for (k = 1; k <= advances; ++k) {
      double depth;
      CHECK(rockcut_sim_pass_depth(sim, (double)k * h, &depth));
      CHECK(rockcut_sim_advance(sim, h, depth));
      CHECK(rockcut_sim_outputs(sim, &out));
      if (out.mean_normal_force_n > peak) peak = out.mean_normal_force_n;
    }
    printf("pass %d at x = %.4f m: energy %.6g J, peak normal force %.6g N\n", pass + 1,
           plan.pass_x_m[pass], out.energy_j - energy_before, peak);
  }
  CHECK(rockcut_sim_end_pass(sim));
  CHECK(rockcut_sim_outputs(sim, &out));
  if (out.has_main_chip) {
    printf("main chip %.4g m², all chips %.4g m², specific energy %.4g J/m³\n",
           out.main_chip_area_m2, out.chip_area_m2, out.specific_energy_j_per_m3);
  } else {
    printf("isolated chipping (groove): chips %.4g m², no specific energy\n", out.chip_area_m2);
  }
  printf("result energy_j=%.17g normal_force_n=%.17g chip_area_m2=%.17g "
         "specific_energy_j_per_m3=%.17g broken_bonds=%llu steps=%llu has_main_chip=%d\n",
         out.energy_j, out.mean_normal_force_n, out.chip_area_m2, out.specific_energy_j_per_m3,
         (unsigned long long)out.broken_bonds, (unsigned long long)out.steps, out.has_main_chip);
done:
  rockcut_sim_free(sim);
  free(text);
  return code;
}
