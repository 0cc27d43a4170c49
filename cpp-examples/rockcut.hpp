// A small RAII wrapper over the rockcut C API for C++17: a Simulation owns its handle and
// frees it once; every failing call throws rockcut::Error with the status and the message.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "rockcut.h"

namespace rockcut {

class Error : public std::runtime_error {
 public:
  Error(rockcut_status status, const std::string &message)
      : std::runtime_error(message), status_(status) {}
  rockcut_status status() const noexcept { return status_; }

 private:
  rockcut_status status_;
};

inline void check(rockcut_status status) {
  if (status != ROCKCUT_OK) throw Error(status, rockcut_last_error());
}

inline rockcut_scene default_scene() {
  rockcut_scene scene;
  check(rockcut_scene_default(&scene));
  return scene;
}

class Simulation {
 public:
  explicit Simulation(const rockcut_scene &scene) { check(rockcut_sim_new(&scene, out())); }
  static Simulation from_text(const std::string &scene_text) {
    Simulation s;
    check(rockcut_sim_new_from_text(scene_text.c_str(), s.out()));
    return s;
  }
  static Simulation restore(const std::vector<std::uint8_t> &state, std::uint32_t threads = 1) {
    Simulation s;
    check(rockcut_sim_restore(state.data(), state.size(), threads, s.out()));
    return s;
  }

  rockcut_plan plan() const {
    rockcut_plan p;
    check(rockcut_sim_plan(get(), &p));
    return p;
  }
  double pass_depth(double time_s) const {
    double depth;
    check(rockcut_sim_pass_depth(get(), time_s, &depth));
    return depth;
  }
  void set_lateral_position(double x_m) { check(rockcut_sim_set_lateral_position(get(), x_m)); }
  void advance(double interval_s, double penetration_m) {
    check(rockcut_sim_advance(get(), interval_s, penetration_m));
  }
  void end_pass() { check(rockcut_sim_end_pass(get())); }
  rockcut_outputs outputs() const {
    rockcut_outputs o;
    check(rockcut_sim_outputs(get(), &o));
    return o;
  }
  std::vector<rockcut_force_point> curve(std::uint32_t pass_index) const {
    std::size_t len = 0;
    check(rockcut_sim_curve(get(), pass_index, nullptr, 0, &len));
    std::vector<rockcut_force_point> points(len);
    check(rockcut_sim_curve(get(), pass_index, points.data(), points.size(), &len));
    return points;
  }
  std::vector<std::uint8_t> save() const {
    std::size_t len = 0;
    check(rockcut_sim_save(get(), nullptr, 0, &len));
    std::vector<std::uint8_t> bytes(len);
    check(rockcut_sim_save(get(), bytes.data(), bytes.size(), &len));
    return bytes;
  }

 private:
  Simulation() = default;
  struct Free {
    void operator()(rockcut_sim *s) const noexcept { rockcut_sim_free(s); }
  };
  rockcut_sim *get() const { return handle_.get(); }
  // Receives a new handle from a C call; the previous one (none here) is freed.
  struct Out {
    std::unique_ptr<rockcut_sim, Free> &owner;
    rockcut_sim *raw = nullptr;
    ~Out() {
      if (raw) owner.reset(raw);
    }
    operator rockcut_sim **() { return &raw; }
  };
  Out out() { return Out{handle_}; }
  std::unique_ptr<rockcut_sim, Free> handle_;
};

}  // namespace rockcut
