// Bounds-checked reading of glTF accessors (bake-internal): the animation
// importer's and the skinned-mesh reader's.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "gltf_document.h"
#include "wavanim/base/error.h"

namespace wavanim {

// Bounds-checked reading of accessor data: every offset and size is checked
// against the bufferView and the buffer before any byte is read.
class AccessorReader {
 public:
  AccessorReader(const tinygltf::Model& model, const std::string& file) : model_(model), file_(file) {}

  // Reads `accessor` as `components` floats per element (normalised integers
  // are converted as the glTF specification says).
  std::vector<float> Read(int accessor_index, int components, const std::string& where) const {
    if (accessor_index < 0 || accessor_index >= static_cast<int>(model_.accessors.size()))
      Fail(where, "accessor index " + std::to_string(accessor_index) + " out of range");
    const std::string path = "accessors[" + std::to_string(accessor_index) + "]";
    const tinygltf::Accessor& a = model_.accessors[accessor_index];
    const int type_components = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
    if (type_components != components)
      Fail(path, "expected " + std::to_string(components) + " components per element (for " + where + "), found " +
                     std::to_string(type_components));
    if (a.sparse.isSparse) Fail(path, "sparse accessors are not supported");
    const int component_size = tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.componentType));
    if (component_size <= 0) Fail(path, "invalid componentType " + std::to_string(a.componentType));
    if (a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT && !a.normalized)
      Fail(path, "animation data must be float or normalized integers");
    if (a.count > (std::size_t{1} << 28)) Fail(path, "count " + std::to_string(a.count) + " is too large");
    std::vector<float> out(a.count * static_cast<std::size_t>(components), 0.0f);
    if (a.count == 0) return out;
    if (a.bufferView < 0) return out;  // the specification: all zeros
    const std::uint64_t element_size = static_cast<std::uint64_t>(component_size) * components;
    const unsigned char* first = Elements(a, path, element_size);
    const std::uint64_t stride = Stride(a, element_size);
    for (std::size_t e = 0; e < a.count; ++e) {
      const unsigned char* p = first + stride * e;
      for (int c = 0; c < components; ++c) {
        float v = Component(p + static_cast<std::size_t>(c) * component_size, a.componentType);
        if (!std::isfinite(v)) Fail(path, "element " + std::to_string(e) + " is not finite");
        out[e * components + c] = v;
      }
    }
    return out;
  }

  // Reads `accessor` as `components` unsigned integers per element (indices,
  // JOINTS_0): unsigned byte, short or int, each below `bound`.
  std::vector<std::uint32_t> ReadIntegers(int accessor_index, int components, std::uint32_t bound, const std::string& where) const {
    const std::string path = "accessors[" + std::to_string(accessor_index) + "]";
    if (accessor_index < 0 || accessor_index >= static_cast<int>(model_.accessors.size()))
      Fail(where, "accessor index " + std::to_string(accessor_index) + " out of range");
    const tinygltf::Accessor& a = model_.accessors[accessor_index];
    if (tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type)) != components)
      Fail(path, "expected " + std::to_string(components) + " components per element (for " + where + ")");
    if (a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      Fail(path, "expected unsigned integers (for " + where + ")");
    if (a.sparse.isSparse) Fail(path, "sparse accessors are not supported");
    if (a.count > (std::size_t{1} << 28)) Fail(path, "count " + std::to_string(a.count) + " is too large");
    const int component_size = tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.componentType));
    std::vector<std::uint32_t> out(a.count * static_cast<std::size_t>(components), 0);
    if (a.count == 0 || a.bufferView < 0) return out;
    const unsigned char* first = Elements(a, path, static_cast<std::uint64_t>(component_size) * components);
    const std::uint64_t stride = Stride(a, static_cast<std::uint64_t>(component_size) * components);
    for (std::size_t e = 0; e < a.count; ++e)
      for (int c = 0; c < components; ++c) {
        const unsigned char* p = first + stride * e + static_cast<std::size_t>(c) * component_size;
        std::uint32_t v = 0;
        if (component_size == 1) v = *p;
        else if (component_size == 2) { std::uint16_t x; std::memcpy(&x, p, 2); v = x; }
        else std::memcpy(&v, p, 4);
        if (v >= bound) Fail(path, "element " + std::to_string(e) + " is " + std::to_string(v) + ", not below " + std::to_string(bound));
        out[e * components + c] = v;
      }
    return out;
  }

  [[noreturn]] void Fail(const std::string& where, const std::string& what) const { throw ImportError(file_, where, what); }

 private:
  std::uint64_t Stride(const tinygltf::Accessor& a, std::uint64_t element_size) const {
    const tinygltf::BufferView& view = model_.bufferViews[a.bufferView];
    return view.byteStride ? view.byteStride : element_size;
  }
  // The first element's bytes, after every offset and size is checked.
  const unsigned char* Elements(const tinygltf::Accessor& a, const std::string& path, std::uint64_t element_size) const {
    if (a.bufferView >= static_cast<int>(model_.bufferViews.size()))
      Fail(path + ".bufferView", "index " + std::to_string(a.bufferView) + " out of range");
    const tinygltf::BufferView& view = model_.bufferViews[a.bufferView];
    const std::string view_path = "bufferViews[" + std::to_string(a.bufferView) + "]";
    if (view.buffer < 0 || view.buffer >= static_cast<int>(model_.buffers.size()))
      Fail(view_path + ".buffer", "index " + std::to_string(view.buffer) + " out of range");
    const std::vector<unsigned char>& data = model_.buffers[view.buffer].data;
    const std::uint64_t stride = Stride(a, element_size);
    if (stride < element_size) Fail(view_path + ".byteStride", "smaller than an element");
    const std::uint64_t view_end = static_cast<std::uint64_t>(view.byteOffset) + view.byteLength;
    if (view_end > data.size()) Fail(view_path, "extends past the end of its buffer");
    const std::uint64_t first = static_cast<std::uint64_t>(view.byteOffset) + a.byteOffset;
    const std::uint64_t last_end = first + stride * (a.count - 1) + element_size;
    if (last_end > view_end) Fail(path, "extends past the end of its bufferView");
    return data.data() + first;
  }
  static float Component(const unsigned char* p, int type) {
    switch (type) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: { float v; std::memcpy(&v, p, 4); return v; }
      case TINYGLTF_COMPONENT_TYPE_BYTE: { std::int8_t v; std::memcpy(&v, p, 1); return std::max(v / 127.0f, -1.0f); }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return *p / 255.0f;
      case TINYGLTF_COMPONENT_TYPE_SHORT: { std::int16_t v; std::memcpy(&v, p, 2); return std::max(v / 32767.0f, -1.0f); }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { std::uint16_t v; std::memcpy(&v, p, 2); return v / 65535.0f; }
      default: { std::uint32_t v; std::memcpy(&v, p, 4); return static_cast<float>(v) / 4294967295.0f; }
    }
  }

  const tinygltf::Model& model_;
  const std::string& file_;
};

}  // namespace wavanim
