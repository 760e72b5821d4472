// scene_render.hpp: what the renderer draws of a scene: its render model, the display
// checks a compiled scene cannot make, decimated display copies.
#pragma once

#include <cstddef>
#include <vector>

#include "hapto/engine/scene/scene_model.hpp"
#include "hapto/render/render_model.hpp"

namespace hapto::view {

// what the renderer draws of a compiled scene (meshes, primitives, walls, cameras, lights);
// scene_object_of (optional) gets the scene object each render object shows (moving
// bodies are render objects, so a snapshot can pose them)
// the soft body model of scene object `object`, or null
const engine::SoftObjectModel* soft_model_of(const engine::SceneModel& scene, int object);

render::RenderModelDef render_model_for(const engine::SceneModel& scene,
                                        std::vector<int>* scene_object_of = nullptr);

// what render_model_for would refuse of the display and a compiled scene cannot know: a
// display texture on a mesh file without UVs (InputError at its display.texture)
void check_display(const engine::SceneModel& scene);

// a display copy with about `triangles` triangles (meshoptimizer); the haptic mesh is
// untouched, so what the hand feels does not change
render::Geometry decimated(render::Geometry g, std::size_t triangles);

}  // namespace hapto::view
