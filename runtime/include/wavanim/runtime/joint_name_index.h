// Joints of a skeleton by name, hashed: for code that looks up a name per
// joint (mirroring, pairing), where Skeleton::FindJoint's scan would make the
// work quadratic in the joint count. A snapshot: build it after the names
// are final.
#pragma once

#include <string>
#include <string_view>
#include <unordered_map>

#include "wavanim/runtime/skeleton.h"

namespace wavanim {

class JointNameIndex {
 public:
  explicit JointNameIndex(const Skeleton& skeleton) {
    index_.reserve(skeleton.joints.size());
    for (int j = 0; j < skeleton.joint_count(); ++j) index_.emplace(skeleton.joints[j].name, j);  // the first of equal names
  }
  int Find(std::string_view name) const {  // -1 if absent
    const auto it = index_.find(std::string(name));
    return it == index_.end() ? -1 : it->second;
  }

 private:
  std::unordered_map<std::string, int> index_;
};

}  // namespace wavanim
