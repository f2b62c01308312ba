// Rigid alignment of a pose's root to point targets (docs/poser.md#start).
//
// A cold solve starts far better when the start pose already stands where the
// targets are and faces their way: the component-mean start is only a shape,
// and its root has to be placed before its constraint energy says anything.
#pragma once

#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "wavanim/runtime/skeleton.h"
#include "wavanim/ik/constraints.h"

namespace wavanim {

// Moves and turns the root of `values` (one value per channel of `skeleton`)
// so that the body points best fit the targets in the least-squares sense:
// with three or more points the rotation and translation of Kabsch's method
// (SVD of the cross-covariance, reflection excluded); with one or two the
// translation only. Writes the root's translation and Euler channels (those it
// has); the other channels are unchanged. points.size() must equal targets.size().
void AlignRootToPoints(const Skeleton& skeleton, std::span<float> values, std::span<const BodyPoint> points, std::span<const glm::dvec3> targets);

// The 3D point targets among `constraints` (point and fixed constraints in
// world space), as body points and targets for AlignRootToPoints.
void PointTargets(std::span<const Constraint> constraints, std::vector<BodyPoint>& points, std::vector<glm::dvec3>& targets);

}  // namespace wavanim
