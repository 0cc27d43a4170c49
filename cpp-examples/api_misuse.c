/* Calls every function of the rockcut C API with NULL handles, NULL out-pointers, NaN and
 * out-of-range values, and checks that each returns the documented status with a message,
 * writes no output, and does not crash. Exit status 0 when every check holds.
 *
 * usage: api_misuse scene.toml   (a tiny scene: scenes/tiny.toml) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rockcut.h"

static int failures = 0;

static void expect(const char *what, rockcut_status got, rockcut_status want) {
  const char *message = rockcut_last_error();
  if (got != want) {
    fprintf(stderr, "FAIL %s: status %d, expected %d (%s)\n", what, (int)got, (int)want, message);
    ++failures;
  } else if (want != ROCKCUT_OK && (message == NULL || message[0] == '\0')) {
    fprintf(stderr, "FAIL %s: no message\n", what);
    ++failures;
  } else if (want != ROCKCUT_OK) {
    printf("ok   %-58s -> %d: %.90s\n", what, (int)got, message);
  }
}

static void expect_mentions(const char *what, const char *word) {
  if (strstr(rockcut_last_error(), word) == NULL) {
    fprintf(stderr, "FAIL %s: message does not name `%s`: %s\n", what, word, rockcut_last_error());
    ++failures;
  }
}

#define EXPECT(call, want) expect(#call, (call), (want))

/* rockcut_scene as a host built against version 0.1 lays it out: it ends at specimen_cache,
 * before edge_radius_m (added in 0.2). */
typedef struct scene_v0_1 {
  size_t struct_size;
  const char *material;
  double grain_scale, block_width_m, block_height_m;
  uint64_t seed;
  double penetration_m, spacing_m, tip_width_m, flank_angle_deg, cutter_radius_m,
      translational_speed_m_per_s, rate_scale, damping, tool_friction;
  uint32_t threads;
  const char *specimen_file, *specimen_cache;
} scene_v0_1;

static char *read_text(const char *path) {
  FILE *f = fopen(path, "rb");
  char *text;
  size_t n;
  if (!f) return NULL;
  text = calloc(1, 1 << 16);
  n = text ? fread(text, 1, (1 << 16) - 1, f) : 0;
  fclose(f);
  if (text && n == 0) {
    free(text);
    return NULL;
  }
  return text;
}

int main(int argc, char **argv) {
  const double nan = NAN;
  rockcut_scene scene, bad;
  rockcut_sim *sim = NULL, *other = (rockcut_sim *)0x1;
  rockcut_outputs out;
  rockcut_plan plan;
  rockcut_cut_result result;
  rockcut_optimum optimum;
  rockcut_force_point points[2];
  uint8_t byte_buffer[16];
  uint32_t major, minor, patch;
  size_t len = 12345;
  double depth = -7.0, spacings[2] = {0.02, 0.025};
  char *text;
  int i;

  if (argc < 2 || (text = read_text(argv[1])) == NULL) {
    fprintf(stderr, "usage: api_misuse scene.toml\n");
    return 2;
  }

  /* Version and defaults. */
  EXPECT(rockcut_version(NULL, &minor, &patch), ROCKCUT_ERR_NULL_POINTER);
  EXPECT(rockcut_version(&major, &minor, &patch), ROCKCUT_OK);
  if (major != ROCKCUT_VERSION_MAJOR || minor != ROCKCUT_VERSION_MINOR) ++failures;
  EXPECT(rockcut_scene_default(NULL), ROCKCUT_ERR_NULL_POINTER);
  EXPECT(rockcut_scene_default(&scene), ROCKCUT_OK);

  /* Creating: NULL pointers, bad numbers, bad strings, bad text; *out untouched on failure. */
  EXPECT(rockcut_sim_new(NULL, &sim), ROCKCUT_ERR_NULL_POINTER);
  EXPECT(rockcut_sim_new(&scene, NULL), ROCKCUT_ERR_NULL_POINTER);
  bad = scene;
  bad.struct_size = 8;
  EXPECT(rockcut_sim_new(&bad, &sim), ROCKCUT_ERR_INVALID_ARGUMENT);
  expect_mentions("struct_size", "struct_size");
  bad = scene;
  bad.edge_radius_m = -0.001;
  EXPECT(rockcut_sim_new(&bad, &sim), ROCKCUT_ERR_INVALID_ARGUMENT);
  expect_mentions("negative edge radius", "edge_radius_m");
  bad = scene;
  bad.edge_radius_m = 0.006; /* the two roundings would overlap on the 8.4 mm tip */
  EXPECT(rockcut_sim_new(&bad, &sim), ROCKCUT_ERR_INVALID_ARGUMENT);
  expect_mentions("edge radius beyond the tip", "edge_radius_m");
  EXPECT(rockcut_scene_init(NULL, sizeof(rockcut_scene)), ROCKCUT_ERR_NULL_POINTER);
  EXPECT(rockcut_scene_init(&bad, sizeof(rockcut_scene) + 8), ROCKCUT_ERR_INVALID_ARGUMENT);
  expect_mentions("unknown struct size", "struct_size");
  {
    /* A 0.1 host: its struct, allocated at its own size (valgrind sees any access past it),
     * filled by the exported function (the parentheses bypass this header's macro), then read
     * as that layout: its bad penetration is what gets refused. */
    scene_v0_1 *old = malloc(sizeof *old);
    if (old == NULL) return 2;
    EXPECT((rockcut_scene_default)(NULL), ROCKCUT_ERR_NULL_POINTER);
    expect_mentions("0.1's entry point named", "rockcut_scene_default");
    EXPECT((rockcut_scene_default)((rockcut_scene *)old), ROCKCUT_OK);
    if (old->struct_size != sizeof *old || old->tip_width_m != scene.tip_width_m) {
      fprintf(stderr, "FAIL 0.1 defaults: struct_size %zu\n", old->struct_size);
      ++failures;
    }
    old->penetration_m = -0.004;
    EXPECT(rockcut_sim_new((const rockcut_scene *)old, &sim), ROCKCUT_ERR_INVALID_ARGUMENT);
    expect_mentions("a 0.1 layout read as 0.1", "penetration_m");
    free(old);
  }
  bad = scene;
  bad.penetration_m = nan;
  EXPECT(rockcut_sim_new(&bad, &sim), ROCKCUT_ERR_INVALID_ARGUMENT);
  expect_mentions("NaN penetration", "penetration_m");
  bad = scene;
  bad.penetration_m = -0.004;
  EXPECT(rockcut_sim_new(&bad, &sim), ROCKCUT_ERR_INVALID_ARGUMENT);
  bad = scene;
  bad.spacing_m = 0.001; /* below the tip width */
  EXPECT(rockcut_sim_new(&bad, &sim), ROCKCUT_ERR_INVALID_ARGUMENT);
  expect_mentions("narrow spacing", "spacing_m");
  bad = scene;
  bad.grain_scale = 1e6;
  EXPECT(rockcut_sim_new(&bad, &sim), ROCKCUT_ERR_INVALID_ARGUMENT);
  expect_mentions("grain scale", "grain_scale");
  bad = scene;
  bad.damping = 1.5;
  EXPECT(rockcut_sim_new(&bad, &sim), ROCKCUT_ERR_INVALID_ARGUMENT);
  bad = scene;
  bad.threads = 0;
  EXPECT(rockcut_sim_new(&bad, &sim), ROCKCUT_ERR_INVALID_ARGUMENT);
  bad = scene;
  bad.rate_scale = 0.5;
  EXPECT(rockcut_sim_new(&bad, &sim), ROCKCUT_ERR_INVALID_ARGUMENT);
  bad = scene;
  bad.material = "unobtainium";
  EXPECT(rockcut_sim_new(&bad, &sim), ROCKCUT_ERR_UNKNOWN_MATERIAL);
  bad = scene;
  bad.material = "\xff\xfe";
  EXPECT(rockcut_sim_new(&bad, &sim), ROCKCUT_ERR_INVALID_ARGUMENT);
  bad = scene;
  bad.specimen_file = "/no/such/specimen.json";
  EXPECT(rockcut_sim_new(&bad, &sim), ROCKCUT_ERR_IO);
  EXPECT(rockcut_sim_new_from_text(NULL, &sim), ROCKCUT_ERR_NULL_POINTER);
  EXPECT(rockcut_sim_new_from_text(text, NULL), ROCKCUT_ERR_NULL_POINTER);
  EXPECT(rockcut_sim_new_from_text("grain_scael = 3.0", &sim), ROCKCUT_ERR_PARSE);
  expect_mentions("misspelt field", "grain_scael");
  EXPECT(rockcut_sim_new_from_text("{\"lcm\": {\"penetration_m\": -1}}", &sim),
         ROCKCUT_ERR_INVALID_ARGUMENT);
  EXPECT(rockcut_sim_restore(NULL, 10, 1, &sim), ROCKCUT_ERR_NULL_POINTER);
  EXPECT(rockcut_sim_restore(byte_buffer, 0, 1, &sim), ROCKCUT_ERR_PARSE);
  memset(byte_buffer, 0xab, sizeof byte_buffer);
  EXPECT(rockcut_sim_restore(byte_buffer, sizeof byte_buffer, 1, &sim), ROCKCUT_ERR_PARSE);
  if (sim != NULL) {
    fprintf(stderr, "FAIL: a failed create wrote *out\n");
    ++failures;
  }

  /* NULL handles everywhere. */
  EXPECT(rockcut_sim_set_lateral_position(NULL, 0.03), ROCKCUT_ERR_NULL_POINTER);
  EXPECT(rockcut_sim_advance(NULL, 1e-5, 0.0), ROCKCUT_ERR_NULL_POINTER);
  EXPECT(rockcut_sim_end_pass(NULL), ROCKCUT_ERR_NULL_POINTER);
  EXPECT(rockcut_sim_outputs(NULL, &out), ROCKCUT_ERR_NULL_POINTER);
  EXPECT(rockcut_sim_plan(NULL, &plan), ROCKCUT_ERR_NULL_POINTER);
  EXPECT(rockcut_sim_pass_depth(NULL, 0.0, &depth), ROCKCUT_ERR_NULL_POINTER);
  EXPECT(rockcut_sim_curve(NULL, 0, points, 2, &len), ROCKCUT_ERR_NULL_POINTER);
  EXPECT(rockcut_sim_save(NULL, byte_buffer, sizeof byte_buffer, &len), ROCKCUT_ERR_NULL_POINTER);
  (void)other;
  rockcut_sim_free(NULL); /* a no-op */

  /* A live handle with bad arguments. */
  EXPECT(rockcut_sim_new_from_text(text, &sim), ROCKCUT_OK);
  EXPECT(rockcut_sim_outputs(sim, NULL), ROCKCUT_ERR_NULL_POINTER);
  EXPECT(rockcut_sim_plan(sim, NULL), ROCKCUT_ERR_NULL_POINTER);
  EXPECT(rockcut_sim_plan(sim, &plan), ROCKCUT_OK);
  EXPECT(rockcut_sim_pass_depth(sim, nan, &depth), ROCKCUT_ERR_INVALID_ARGUMENT);
  EXPECT(rockcut_sim_pass_depth(sim, 0.0, NULL), ROCKCUT_ERR_NULL_POINTER);
  if (depth != -7.0) {
    fprintf(stderr, "FAIL: a failed call wrote its output\n");
    ++failures;
  }
  EXPECT(rockcut_sim_advance(sim, 1e-5, 0.001), ROCKCUT_ERR_INVALID_ARGUMENT); /* no cutter yet */
  expect_mentions("advance without cutter", "penetration_m");
  EXPECT(rockcut_sim_set_lateral_position(sim, nan), ROCKCUT_ERR_INVALID_ARGUMENT);
  expect_mentions("NaN position", "lateral_position_m");
  EXPECT(rockcut_sim_set_lateral_position(sim, -1.0), ROCKCUT_ERR_INVALID_ARGUMENT);
  EXPECT(rockcut_sim_set_lateral_position(sim, 1e9), ROCKCUT_ERR_INVALID_ARGUMENT);
  EXPECT(rockcut_sim_set_lateral_position(sim, plan.pass_x_m[0]), ROCKCUT_OK);
  EXPECT(rockcut_sim_advance(sim, nan, 0.0), ROCKCUT_ERR_INVALID_ARGUMENT);
  expect_mentions("NaN interval", "interval_s");
  EXPECT(rockcut_sim_advance(sim, -1e-5, 0.0), ROCKCUT_ERR_INVALID_ARGUMENT);
  EXPECT(rockcut_sim_advance(sim, 0.0, 0.0), ROCKCUT_ERR_INVALID_ARGUMENT);
  EXPECT(rockcut_sim_advance(sim, INFINITY, 0.0), ROCKCUT_ERR_INVALID_ARGUMENT);
  EXPECT(rockcut_sim_advance(sim, 1e-5, nan), ROCKCUT_ERR_INVALID_ARGUMENT);
  EXPECT(rockcut_sim_advance(sim, 1e-5, 1.0), ROCKCUT_ERR_INVALID_ARGUMENT); /* too deep */
  EXPECT(rockcut_sim_advance(sim, 2e-5, 0.001), ROCKCUT_OK);
  EXPECT(rockcut_sim_set_lateral_position(sim, plan.pass_x_m[1]), ROCKCUT_ERR_INVALID_ARGUMENT);
  expect_mentions("move while in the rock", "lift it out");
  EXPECT(rockcut_sim_curve(sim, 0, points, 2, NULL), ROCKCUT_ERR_NULL_POINTER);
  EXPECT(rockcut_sim_curve(sim, 7, points, 2, &len), ROCKCUT_ERR_INVALID_ARGUMENT);
  expect_mentions("pass index", "pass_index");
  EXPECT(rockcut_sim_curve(sim, 0, NULL, 0, &len), ROCKCUT_OK);
  EXPECT(rockcut_sim_save(sim, byte_buffer, 0, NULL), ROCKCUT_ERR_NULL_POINTER);
  EXPECT(rockcut_sim_save(sim, byte_buffer, sizeof byte_buffer, &len),
         ROCKCUT_ERR_BUFFER_TOO_SMALL);
  if (len <= sizeof byte_buffer) {
    fprintf(stderr, "FAIL: BUFFER_TOO_SMALL did not report the size needed\n");
    ++failures;
  }
  EXPECT(rockcut_sim_outputs(sim, &out), ROCKCUT_OK);
  if (!out.stable || out.passes != 1) ++failures;

  /* Whole runs with bad arguments (none starts running). */
  EXPECT(rockcut_cut_run(NULL, &result), ROCKCUT_ERR_NULL_POINTER);
  EXPECT(rockcut_cut_run(&scene, NULL), ROCKCUT_ERR_NULL_POINTER);
  bad = scene;
  bad.tip_width_m = nan;
  EXPECT(rockcut_cut_run(&bad, &result), ROCKCUT_ERR_INVALID_ARGUMENT);
  EXPECT(rockcut_sweep_run(&scene, NULL, 2, 1, &result, &optimum), ROCKCUT_ERR_NULL_POINTER);
  EXPECT(rockcut_sweep_run(&scene, spacings, 2, 1, NULL, &optimum), ROCKCUT_ERR_NULL_POINTER);
  EXPECT(rockcut_sweep_run(&scene, spacings, 2, 1, &result, NULL), ROCKCUT_ERR_NULL_POINTER);
  EXPECT(rockcut_sweep_run(&scene, spacings, 0, 1, &result, &optimum),
         ROCKCUT_ERR_INVALID_ARGUMENT);
  /* A count far beyond the array is refused before the array is read (valgrind would see). */
  EXPECT(rockcut_sweep_run(&scene, spacings, 100000000, 1, &result, &optimum),
         ROCKCUT_ERR_INVALID_ARGUMENT);
  spacings[0] = nan;
  EXPECT(rockcut_sweep_run(&scene, spacings, 1, 1, &result, &optimum),
         ROCKCUT_ERR_INVALID_ARGUMENT);
  spacings[0] = 0.02;
  EXPECT(rockcut_sweep_run(&scene, spacings, 1, 0, &result, &optimum),
         ROCKCUT_ERR_INVALID_ARGUMENT);

  rockcut_sim_free(sim);

  /* Create and free repeatedly: valgrind checks that nothing leaks. */
  for (i = 0; i < 5; ++i) {
    sim = NULL;
    EXPECT(rockcut_sim_new_from_text(text, &sim), ROCKCUT_OK);
    rockcut_sim_free(sim);
  }
  free(text);
  printf("%s: %d failure(s)\n", failures ? "FAILED" : "passed", failures);
  return failures ? 1 : 0;
}
