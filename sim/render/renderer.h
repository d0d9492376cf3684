// Off-screen renderer of sim::SceneSnapshot: OSMesa (software OpenGL, no X, no GPU).
//
//   naowalk::render::Renderer renderer(options);       // allocates everything
//   naowalk::render::Image image = renderer.Render(snapshot);
//   naowalk::render::WritePng("frame.png", image);
//
// The scene: sky, a 30 x 20 m green field (x in [-15, 15], y in [-10, 10]) with white
// border, midline x = 0 and centre circle r = 2 m, a faint 1 m grid, each shape lit and
// coloured by its BodyPart, with a dark shadow projected onto z = 0 from a fixed sun.
// Overlays: planned footholds (foot-sized rectangles at (x, y, yaw)), the ZMP trace
// (red, on the ground), the COM trace (blue, drawn on top of the robot), the support-foot
// marker (yellow ring) and a HUD line of time, forward speed and phase.
#pragma once

#include <array>
#include <cstdint>
#include <memory>

#include "sim/render/camera.h"
#include "sim/render/image.h"
#include "sim/render/render_options.h"
#include "sim/scene.h"

namespace naowalk::render {

// Background (sky) colour: every pixel that no geometry covers has exactly this value.
inline constexpr std::array<uint8_t, 3> kSkyRgb{158, 190, 224};

// Direction towards the sun in the world frame W (unnormalised). It lights the shapes and
// casts their shadows: a point p lands at p - (p_z / l_z) l on the ground z = 0.
inline constexpr std::array<double, 3> kSunDirection_W{-0.3, -0.45, 1.0};

// Colour of each BodyPart, indexed by static_cast<int>(part).
inline constexpr std::array<std::array<uint8_t, 3>, 6> kBodyPartRgb{{
    {70, 110, 200},   // kTorso: blue
    {235, 235, 235},  // kHead: white
    {230, 140, 40},   // kArm: orange
    {150, 150, 160},  // kLeg: grey
    {60, 60, 70},     // kFoot: near black
    {190, 60, 160},   // kOther: magenta
}};

class Renderer {
 public:
  // Creates the OSMesa context, its colour/depth/stencil buffers and the shape meshes.
  // One context per Renderer; a Renderer may be used from one thread at a time.
  // Throws std::invalid_argument for bad options (see ValidateRenderOptions) and
  // std::runtime_error if OSMesa cannot create a context.
  explicit Renderer(const RenderOptions& options);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;

  // Draws `scene` and reads it back: width x height RGB, top row first. Deterministic:
  // the same snapshot and options give byte-identical images, from any Renderer.
  // Throws std::runtime_error if the context cannot be made current.
  Image Render(const naowalk::sim::SceneSnapshot& scene);

  // The camera Render uses for `scene` (see ComputeCameraPose).
  CameraPose Camera(const naowalk::sim::SceneSnapshot& scene) const;

  const RenderOptions& options() const { return options_; }

 private:
  struct Impl;  // OSMesa context, buffers, display lists (renderer.cc)
  RenderOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace naowalk::render
