// The float's heave dynamics in the pool (docs/physics.md §2.1): buoyancy from the displaced volume
// (hull, syringes from the TRUE piston position, hull compression, Boyle-compressed trapped air,
// thermal expansion, emergence), quadratic and linear drag, added mass, the ice sheet and the floor as
// unilateral spring-dampers. Depth z is of the float's top, positive down.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "sim/params.h"
#include "sim/rng.h"

namespace fs::sim {

enum class ContactSurface { Ice, Floor };

// One continuous contact with the ice sheet or the pool floor: a scoring event.
struct ContactEvent {
  ContactSurface surface;
  double start_s = 0.0;
  double end_s = -1.0;  // < 0 while still in contact
  double max_force_n = 0.0;
  double max_penetration_m = 0.0;
  double impact_speed_m_s = 0.0;  // |velocity| when contact began
  int touches = 1;                // bounces closer than kContactMergeS count as one contact
};

inline constexpr double kContactMergeS = 2.0;

// The plant's contact events in fixed storage (it also runs on ESPA in HIL mode: no allocation after
// construction). Bounces merge, so a mission has a handful; past kMaxContacts the newest contact is
// dropped and counted.
class ContactLog {
 public:
  static constexpr size_t kMaxContacts = 48;
  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool push_back(const ContactEvent& ev) {
    if (size_ == kMaxContacts) {
      ++dropped_;
      return false;
    }
    events_[size_++] = ev;
    return true;
  }
  size_t dropped() const { return dropped_; }
  ContactEvent& operator[](size_t i) { return events_[i]; }
  const ContactEvent& operator[](size_t i) const { return events_[i]; }
  const ContactEvent& front() const { return events_[0]; }
  const ContactEvent& back() const { return events_[size_ - 1]; }
  const ContactEvent* begin() const { return events_.data(); }
  const ContactEvent* end() const { return events_.data() + size_; }
  operator std::vector<ContactEvent>() const { return std::vector<ContactEvent>(begin(), end()); }

 private:
  std::array<ContactEvent, kMaxContacts> events_{};
  size_t size_ = 0;
  size_t dropped_ = 0;
};

class Plant {
 public:
  Plant(const SimParams& params, Rng rng);

  // Advances by dt with the syringe fill fraction u (0 = empty, floats; 1 = full, sinks).
  void step(double dt_s, double u_true);

  double timeS() const { return t_; }
  double topDepthM() const { return z_; }
  double bottomDepthM() const { return z_ + p_.hull.length_m; }
  double velocityMS() const { return v_; }  // positive down
  double iceForceN() const { return f_ice_; }
  double floorForceN() const { return f_floor_; }
  bool iceArmed() const { return ice_armed_; }
  void clearIce() { ice_cleared_ = true; }
  // The sheet covers the pool once the mission has begun (before that the float is in the deployment
  // hole) and the float has dived below pool.ice_arm_top_depth_m.
  void allowIce() { ice_allowed_ = true; }
  // A held float stays where it is (hand on the hull); time still runs.
  void setHeld(bool held) {
    held_ = held;
    if (held) v_ = 0.0;
  }
  bool held() const { return held_; }
  bool iceCleared() const { return ice_cleared_; }
  double hullTemperatureC() const;
  const ContactLog& contacts() const { return contacts_; }

  // The model's terms, exposed so tests can check them against docs/physics.md's analytic values.
  double density() const { return rho_; }
  double totalMassKg() const;  // dry + added
  double displacedVolumeM3(double top_depth_m, double u) const;
  double airVolumeM3(double top_depth_m) const;              // Boyle, at the water temperature
  double emergedVolumeM3(double top_depth_m) const;          // hull above the waterline
  double netDownForceN(double top_depth_m, double u) const;  // gravity - buoyancy, no drag/contact
  double neutralU(double top_depth_m) const;  // u of neutral buoyancy (may fall outside [0, 1])

  void setState(double top_depth_m, double velocity_m_s) {
    z_ = top_depth_m;
    v_ = velocity_m_s;
  }

 private:
  void trackContact(ContactSurface surface, double force_n, double penetration_m, int& open_index);

  SimParams p_;
  Rng rng_;
  double rho_;
  double area_;
  double t_ = 0.0;
  double z_;
  double v_ = 0.0;
  double w_water_ = 0.0;
  double f_ice_ = 0.0;
  double f_floor_ = 0.0;
  bool ice_armed_ = false;
  bool ice_cleared_ = false;
  bool ice_allowed_ = false;
  bool held_ = false;
  int open_ice_ = -1;
  int open_floor_ = -1;
  ContactLog contacts_;
};

}  // namespace fs::sim
