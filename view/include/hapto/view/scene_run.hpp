// scene_run.hpp: a scene run headless in virtual time on the simulated device, with the
// scene's scripted hand, and the render model of a scene.
#pragma once

#include <functional>
#include <memory>

#include "hapto/device/sim/sim_device.hpp"
#include "hapto/engine/haptics/haptic_loop.hpp"
#include "hapto/engine/scene/scene_model.hpp"
#include "hapto/render/render_model.hpp"

namespace hapto::view {

// what the renderer draws of a compiled scene (meshes, primitives, walls, cameras, lights);
// scene_object_of (optional) gets the scene object each render object shows (moving
// bodies are render objects, so a snapshot can pose them)
render::RenderModelDef render_model_for(const engine::SceneModel& scene,
                                        std::vector<int>* scene_object_of = nullptr);

// what render_model_for would refuse of the display and a compiled scene cannot know: a
// display texture on a mesh file without UVs (InputError at its display.texture)
void check_display(const engine::SceneModel& scene);

// a display copy with about `triangles` triangles (meshoptimizer); the haptic mesh is
// untouched, so what the hand feels does not change
render::Geometry decimated(render::Geometry g, std::size_t triangles);

// the simulated device and the haptic loop on a scene, in virtual time
class SceneRun {
 public:
  explicit SceneRun(const engine::SceneModel& scene);
  // run the haptic loop for `seconds` of virtual time
  void advance(double seconds);
  const engine::HapticLoop& loop() const { return *loop_; }
  const device::SimDevice& device() const { return *device_; }
  render::RenderSnapshot snapshot(int camera) const;

 private:
  const engine::SceneModel& scene_;
  std::unique_ptr<device::SimDevice> device_;
  std::unique_ptr<engine::HapticLoop> loop_;
  double period_s_;
};

}  // namespace hapto::view
