#include "draco_baseline.h"

#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/point_cloud/point_cloud_builder.h>

#include "wavanim/base/error.h"

namespace wavanim::cli {

namespace {

DracoResult EncodeDecode(const capture::PointCloud& cloud, int bits) {
  draco::PointCloudBuilder builder;
  builder.Start(static_cast<draco::PointIndex::ValueType>(cloud.size()));
  const int pos = builder.AddAttribute(draco::GeometryAttribute::POSITION, 3, draco::DT_FLOAT32);
  builder.SetAttributeValuesForAllPoints(pos, cloud.positions.data(), sizeof(glm::vec3));
  if (cloud.has_normals()) {
    const int n = builder.AddAttribute(draco::GeometryAttribute::NORMAL, 3, draco::DT_FLOAT32);
    builder.SetAttributeValuesForAllPoints(n, cloud.normals.data(), sizeof(glm::vec3));
  }
  if (cloud.has_colors()) {
    const int c = builder.AddAttribute(draco::GeometryAttribute::COLOR, 3, draco::DT_UINT8);
    builder.SetAttributeValuesForAllPoints(c, cloud.colors.data(), 3);
  }
  const std::unique_ptr<draco::PointCloud> pc = builder.Finalize(false);
  draco::Encoder encoder;
  encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, bits);
  encoder.SetAttributeQuantization(draco::GeometryAttribute::NORMAL, 8);
  encoder.SetAttributeQuantization(draco::GeometryAttribute::COLOR, 8);
  draco::EncoderBuffer buffer;
  if (const draco::Status s = encoder.EncodePointCloudToBuffer(*pc, &buffer); !s.ok()) throw Error(std::string("Draco: ") + s.error_msg());
  draco::DecoderBuffer in;
  in.Init(buffer.data(), buffer.size());
  draco::Decoder decoder;
  auto decoded = decoder.DecodePointCloudFromBuffer(&in);
  if (!decoded.ok()) throw Error(std::string("Draco: ") + decoded.status().error_msg());
  const std::unique_ptr<draco::PointCloud> out = std::move(decoded).value();
  const draco::PointAttribute* p = out->GetNamedAttribute(draco::GeometryAttribute::POSITION);
  capture::PointCloud back;
  back.positions.resize(out->num_points());
  for (draco::PointIndex i(0); i < out->num_points(); ++i) p->GetMappedValue(i, &back.positions[i.value()]);
  DracoResult r;
  r.bytes = buffer.size();
  r.position_bits = bits;
  r.psnr = capture::MeasureGeometryPsnr(cloud, back);
  return r;
}

}  // namespace

DracoResult DracoAtD1(const capture::PointCloud& cloud, double d1_db) {
  DracoResult r;
  for (int bits = 1; bits <= 20; ++bits) {
    r = EncodeDecode(cloud, bits);
    if (r.psnr.d1_db >= d1_db) break;
  }
  return r;
}

}  // namespace wavanim::cli
