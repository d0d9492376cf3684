// What the head camera sees of rcssserver3d 0.7.3's field (../shared/reference/nao_simspark.md,
// section 4.1): the corner flags, the goal posts' flags and the field lines (the border, the
// halfway line, both penalty areas and the centre circle as 10 chords), each within the
// RestrictedVisionPerceptor's view cone of 120 x 120 degrees, in the camera's polar coordinates,
// with the stock server's noise (tools/server/vision_noise.h) or without (the reference server's
// addNoise false). A line is clipped to the view cone and sent by the ends of its visible part. The ball (B) is seen
// when its centre is in the cone, as the server sees any object; the players are not seen.
#pragma once

#include <Eigen/Geometry>

#include "tools/protocol/perception_text.h"
#include "tools/server/vision_noise.h"

namespace naowalk::server {

// Fills see->objects and see->lines (their counts too) for a camera at T_WC: field frame, the
// camera looking along its +x, +y to its left, +z up. No allocation.
// `noise` (may be null: none) shifts every point by its calibration offset before the view cone
// decides, and perturbs what is seen.
void SeeField(const Eigen::Isometry3d& T_WC, protocol::SeeText* see, VisionNoise* noise = nullptr);
// Appends the ball (B) at p_WB (field frame, m) to see->objects if its centre is in the camera's
// view cone, after the flags as the server lists it. No allocation.
void SeeBall(const Eigen::Isometry3d& T_WC, const Eigen::Vector3d& p_WB, protocol::SeeText* see,
             VisionNoise* noise = nullptr);

}  // namespace naowalk::server
