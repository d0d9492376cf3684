// A synthetic standing Nao for the renderer's tests and benchmark: no simulator needed.
#pragma once

#include <cmath>

#include "sim/scene.h"

namespace naowalk::render::testing {

inline naowalk::sim::SceneShape Shape(naowalk::sim::ShapeKind kind, std::array<double, 3> size,
                                      std::array<double, 3> p_WS, naowalk::sim::BodyPart part, const char* link,
                                      std::array<double, 4> q_WS = {1.0, 0.0, 0.0, 0.0}) {
  naowalk::sim::SceneShape shape;
  shape.kind = kind;
  shape.size = size;
  shape.p_WS = p_WS;
  shape.q_WS = q_WS;
  shape.part = part;
  shape.link_name = link;
  return shape;
}

// Nao standing at the origin facing +x, with footholds ahead, short COM/ZMP traces and the
// left foot marked as support. Sizes and heights in metres.
inline naowalk::sim::SceneSnapshot StandingNao() {
  using naowalk::sim::BodyPart;
  using naowalk::sim::ShapeKind;
  const double c45 = std::sqrt(0.5);
  naowalk::sim::SceneSnapshot scene;
  scene.time_s = 1.24;
  scene.torso_p_W = {0.0, 0.0, 0.385};
  scene.shapes = {
      Shape(ShapeKind::kBox, {0.10, 0.10, 0.18}, {0.0, 0.0, 0.385}, BodyPart::kTorso, "torso"),
      Shape(ShapeKind::kSphere, {0.065, 0, 0}, {0.0, 0.0, 0.54}, BodyPart::kHead, "head"),
  };
  for (double side : {1.0, -1.0}) {
    scene.shapes.push_back(Shape(ShapeKind::kCylinder, {0.03, 0.07, 0}, {0.0, 0.055 * side, 0.29}, BodyPart::kLeg,
                                 side > 0 ? "lhip" : "rhip", {c45, c45, 0.0, 0.0}));  // axis along y
    scene.shapes.push_back(Shape(ShapeKind::kBox, {0.07, 0.07, 0.12}, {0.01, 0.055 * side, 0.22}, BodyPart::kLeg,
                                 side > 0 ? "lthigh" : "rthigh"));
    scene.shapes.push_back(Shape(ShapeKind::kBox, {0.08, 0.07, 0.11}, {0.005, 0.055 * side, 0.09}, BodyPart::kLeg,
                                 side > 0 ? "lshank" : "rshank"));
    scene.shapes.push_back(Shape(ShapeKind::kBox, {0.16, 0.08, 0.02}, {0.02, 0.055 * side, 0.01}, BodyPart::kFoot,
                                 side > 0 ? "lfoot" : "rfoot"));
    scene.shapes.push_back(Shape(ShapeKind::kCapsule, {0.025, 0.07, 0}, {0.0, 0.098 * side, 0.41}, BodyPart::kArm,
                                 side > 0 ? "lupperarm" : "rupperarm"));
    scene.shapes.push_back(Shape(ShapeKind::kCylinder, {0.022, 0.09, 0}, {0.0, 0.098 * side, 0.31}, BodyPart::kArm,
                                 side > 0 ? "llowerarm" : "rlowerarm"));
  }
  scene.overlay.planned_footholds = {{0.12, 0.055, 0.0}, {0.24, -0.055, 0.0}, {0.36, 0.055, 0.2}};
  for (int i = 0; i <= 20; ++i) {
    const double t = 0.05 * i;
    scene.overlay.com_trace.push_back({-0.2 + 0.2 * t, 0.02 * std::sin(6.0 * t), 0.26});
    scene.overlay.zmp_trace.push_back({-0.2 + 0.2 * t, 0.05 * std::sin(6.0 * t), 0.0});
  }
  scene.overlay.support_foot = 0;
  scene.overlay.support_foot_p_W = {0.02, 0.055, 0.0};
  scene.overlay.phase = "ds";
  scene.overlay.speed_x_mps = 0.12;
  scene.overlay.speed_window_s = 1.0;
  return scene;
}

}  // namespace naowalk::render::testing
