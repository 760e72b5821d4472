// soft_exchange.hpp: what the physics thread tells a haptic thread about a soft body.
//
// After each step of a soft body the physics thread refits one of three surface BVHs to
// the body's deformed surface (world frame) and publishes it with the local model of the
// contact this hand made in that step: the compliance of the loaded patch over the next
// step and the hand force the step was loaded with (docs/soft.md, Feeling it). The haptic
// thread takes the newest slot in place (TripleBuffer::take_fresh): no copy, no
// allocation, no lock, and the writer leaves the slot the reader holds alone. One channel
// per soft body per hand (a TripleBuffer has one reader).
#pragma once

#include <cstdint>
#include <memory>

#include <Eigen/Core>

#include "hapto/core/triple_buffer.hpp"
#include "hapto/engine/geometry/mesh_bvh.hpp"

namespace hapto::engine {

// the tissue at the contact, linearised about the step: a change of the hand force by dF
// moves the loaded patch by -compliance dF over the next step (the hand's force on the
// body is -F)
struct SoftContactModel {
  bool valid = false;  // this hand loaded the body in the step
  Eigen::Matrix3d compliance_m_per_n = Eigen::Matrix3d::Zero();  // symmetric, >= 0 [m/N]
  Eigen::Vector3d force_on_hand_n = Eigen::Vector3d::Zero();     // the step's load [N]
};

struct SoftSurfaceSlot {
  std::unique_ptr<MeshBvh> bvh;   // the deformed surface, world frame (deformable)
  std::uint64_t step = 0;         // the body's steps when published (0: at rest)
  std::uint64_t publication = 0;  // the channel's publications up to this one (0: at rest)
  SoftContactModel contact;
};

struct SoftSurfaceChannel {
  int world_object = -1;           // the HapticWorld object the surface stands for
  int body = -1;                   // the body's index in the SoftWorld
  std::uint64_t publications = 0;  // surfaces published so far (the writer's)
  TripleBuffer<SoftSurfaceSlot> surfaces;
};

}  // namespace hapto::engine
