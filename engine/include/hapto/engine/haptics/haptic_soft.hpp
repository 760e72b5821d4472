// haptic_soft.hpp: the haptic thread's side of the soft bodies.
//
// Each tick: a newer deformed surface of a soft body (soft_exchange.hpp) stands for its
// object in the haptic thread's world from then on, and the proxy on it is carried with
// the surface point it touches; then the contact force the proxy gives on a soft object
// (the rigid god-object force F_r on the deformed surface) is softened by the tissue's
// local model between physics steps. With the loaded patch moving by -C (F - F_s) when
// the hand force changes from the step's load F_s by F - F_s, the proxy K-spring to the
// hand gives
//   F = K (p_proxy - C (F - F_s) - p_hand) = F_r - K C (F - F_s)
//   =>  (I + K C) F = F_r + K C F_s
// continuous in the hand's position, equal to F_r when the tissue has caught up
// (F = F_s), and the series stiffness of proxy and tissue in between (docs/soft.md,
// Feeling it). Nothing allocates: the surfaces are the physics thread's, held in place.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "hapto/engine/haptics/haptic_exchange.hpp"
#include "hapto/engine/haptics/haptic_world.hpp"
#include "hapto/engine/haptics/proxy.hpp"

namespace hapto::engine {

class HapticSoft {
 public:
  // the channels are the exchange's (which outlives this)
  explicit HapticSoft(HapticExchange& exchange);

  bool empty() const noexcept { return current_.empty(); }
  // take the newest surfaces (if any), stand them for their objects, carry the proxy on
  // them (or push out a proxy of this radius a surface moved into) [m]
  void update_surfaces(HapticWorld& world, ProxyState& proxy, double radius, double tol) noexcept;
  // the contact force on a soft object through its local model (unchanged elsewhere)
  void soften(const HapticWorld& world, ContactForce& contact) const noexcept;
  // the step of the surface the object shows now (0: at rest, or not soft)
  std::uint64_t surface_step(int world_object) const noexcept;
  // for a recording: f(channel, publication) for each channel whose surface held now the
  // recording has not been told of yet (every one after forget_recorded())
  template <typename F>
  void for_each_unrecorded(F&& f) noexcept {
    for (std::size_t i = 0; i < current_.size(); ++i) {
      Current& c = current_[i];
      const std::uint64_t publication = c.slot ? c.slot->publication : 0;
      if (c.recorded == publication) continue;
      c.recorded = publication;
      f(static_cast<std::uint32_t>(i), publication);
    }
  }
  void forget_recorded() noexcept {
    for (Current& c : current_) c.recorded = kNotRecorded;
  }

 private:
  struct Current {
    SoftSurfaceChannel* channel = nullptr;
    const SoftSurfaceSlot* slot = nullptr;  // held until the next take
    std::uint64_t recorded = kNotRecorded;  // the publication a recording was last told of
  };
  static constexpr std::uint64_t kNotRecorded = ~std::uint64_t{0};
  static void reseat(const HapticWorld& world, int object, ProxyState& proxy, double tol) noexcept;
  static void push_out(const HapticWorld& world, int object, const Eigen::Vector3d& carried,
                       ProxyState& proxy, double radius, double tol) noexcept;
  std::vector<Current> current_;
};

}  // namespace hapto::engine
