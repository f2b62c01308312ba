// Acclaim ASF (skeleton) / AMC (motion) reader, as written by Vicon and used
// by the CMU database (docs/formats.md#asf-amc).
//
// Each ASF bone becomes a joint at the bone's start; its children are offset
// by length * direction (global axes at rest). With C the rotation of the
// bone's `axis` (angles in the axis' order, innermost first: "XYZ" means
// C = Rz Ry Rx) and M the rotation of its AMC dofs (in their listed order,
// innermost first), the joint's local rotation is L = C M C^-1 (pre_rotation
// = C, post_rotation = C^-1), so that world rotations compose as
// W = W_parent L. The root's `order` gives its channels and rotation order,
// its `orientation` its C. Lengths use `:units length` (1 unit = 1/L inch),
// angles `:units angle` (deg/rad; an AMC ":RADIANS" header overrides).
// Bone translation dofs (tx ty tz l) are rejected: CMU data has none.
#pragma once

#include <string>
#include <string_view>

#include "wavanim/bake/imported_clip.h"

namespace wavanim {

// An AMC file with its ASF. Frames that omit a bone hold its previous value
// (zero before its first appearance).
ImportedClip ImportAsfAmc(std::string_view asf_text, const std::string& asf_name, std::string_view amc_text,
                          const std::string& amc_name, const ImportOptions& options = {});
// An ASF alone: its rest pose as a one-frame clip.
ImportedClip ImportAsf(std::string_view asf_text, const std::string& asf_name, const ImportOptions& options = {});

// Finds the ASF of `amc_path`: options.asf_path, else SS.asf for SS_TT.amc
// in the same folder, else the only .asf there. Throws ImportError.
std::string FindAsfFor(const std::string& amc_path, const ImportOptions& options);
ImportedClip ImportAmcFile(const std::string& amc_path, const ImportOptions& options = {});
ImportedClip ImportAsfFile(const std::string& asf_path, const ImportOptions& options = {});

}  // namespace wavanim
