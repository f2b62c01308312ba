// The `wavanim` Python module (docs/pipeline.md#python): clips as NumPy
// arrays, baked .wclip assets sampled by the runtime, and the tool's commands
// run in-process, so that a Python pipeline gets the CLI's bytes and errors.
// Long calls release the GIL.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <unistd.h>

#include "commands.h"
#include "wavanim/bake/export/export.h"
#include "wavanim/bake/import/import.h"
#include "wavanim/bake/metrics.h"
#include "wavanim/base/error.h"
#include "wavanim/base/text_scanner.h"
#include "wavanim/runtime/clip_base_pose.h"
#include "wavanim/runtime/local_pose.h"
#include "wavanim/runtime/local_to_model.h"
#include "wavanim/runtime/sampling_job.h"
#include "wavanim/runtime/wavelet_clip.h"

namespace py = pybind11;

namespace wavanim::python {
namespace {

// A wavanim error seen from Python: ImportError for a bad file (a subclass
// of ValueError), ValueError for bad arguments.
PyObject* g_import_error = nullptr;

std::string ChannelName(const Skeleton& s, const Channel& c) {
  static const char* kSuffix[] = {"tx", "ty", "tz", "rx", "ry", "rz", "qx", "qy", "qz", "qw", "sx", "sy", "sz"};
  return s.joints[static_cast<std::size_t>(c.joint)].name + "." + kSuffix[static_cast<int>(c.type)];
}

// A clip as imported: the skeleton and the channels, with arrays for both.
class PyClip {
 public:
  explicit PyClip(ImportedClip clip) : clip_(std::move(clip)) {}
  const ImportedClip& imported() const { return clip_; }
  const Skeleton& skeleton() const { return *clip_.clip.skeleton; }

  std::vector<std::string> joint_names() const {
    std::vector<std::string> out;
    for (const Joint& j : skeleton().joints) out.push_back(j.name);
    return out;
  }
  py::array_t<std::int32_t> parents() const {
    py::array_t<std::int32_t> out(skeleton().joint_count());
    for (int j = 0; j < skeleton().joint_count(); ++j) out.mutable_at(j) = skeleton().joints[static_cast<std::size_t>(j)].parent;
    return out;
  }
  py::array_t<double> rest(int what) const {  // 0 translations (J, 3), 1 rotations (J, 4: x y z w), 2 scales (J, 3)
    const int n = skeleton().joint_count(), width = what == 1 ? 4 : 3;
    py::array_t<double> out({n, width});
    for (int j = 0; j < n; ++j) {
      const Transform& r = skeleton().joints[static_cast<std::size_t>(j)].rest;
      const double q[4] = {r.rotation.x, r.rotation.y, r.rotation.z, r.rotation.w};
      for (int c = 0; c < width; ++c) out.mutable_at(j, c) = what == 0 ? r.translation[c] : what == 1 ? q[c] : r.scale[c];
    }
    return out;
  }
  std::vector<std::string> channel_names() const {
    std::vector<std::string> out;
    for (const Channel& c : skeleton().channels) out.push_back(ChannelName(skeleton(), c));
    return out;
  }
  py::array_t<float> channels() const {  // (frames, channels), a copy
    const Clip& c = clip_.clip;
    py::array_t<float> out({c.frame_count, c.channel_count()});
    for (int k = 0; k < c.channel_count(); ++k)
      for (int f = 0; f < c.frame_count; ++f) out.mutable_at(f, k) = c.channel(k)[f];
    return out;
  }
  void set_channels(py::array_t<float, py::array::c_style | py::array::forcecast> values) {
    Clip& c = clip_.clip;
    if (values.ndim() != 2 || values.shape(1) != c.channel_count() || values.shape(0) < 1)
      throw py::value_error("channels: expected an array of shape (frames >= 1, " + std::to_string(c.channel_count()) + "), got " + Shape(values));
    const int frames = static_cast<int>(values.shape(0));
    Clip next;
    next.skeleton = c.skeleton;
    next.sample_rate = c.sample_rate;
    next.Allocate(frames);
    for (int k = 0; k < c.channel_count(); ++k)
      for (int f = 0; f < frames; ++f) {
        const float v = values.at(f, k);
        if (!std::isfinite(v)) throw py::value_error("channels: not finite at frame " + std::to_string(f) + ", channel " + ChannelName(skeleton(), skeleton().channels[static_cast<std::size_t>(k)]));
        next.channel(k)[f] = v;
      }
    c = std::move(next);
  }
  // Joint positions (frames, joints, 3), metres, of the given frames (all when None).
  py::array_t<double> joint_positions(std::optional<std::vector<int>> frames) const {
    const Clip& c = clip_.clip;
    std::vector<int> which;
    if (frames) which = *frames;
    else
      for (int f = 0; f < c.frame_count; ++f) which.push_back(f);
    for (const int f : which)
      if (f < 0 || f >= c.frame_count) throw py::value_error("joint_positions: frame " + std::to_string(f) + " is not in the clip (" + std::to_string(c.frame_count) + " frames)");
    const int n = skeleton().joint_count();
    py::array_t<double> out({static_cast<int>(which.size()), n, 3});
    {
      py::gil_scoped_release release;
      std::vector<TransformT<double>> local(static_cast<std::size_t>(n)), model(static_cast<std::size_t>(n));
      for (std::size_t i = 0; i < which.size(); ++i) {
        ClipFrameLocalPose<double>(c, which[i], local);
        LocalToModelTransforms<double>(skeleton(), local, model);
        for (int j = 0; j < n; ++j)
          for (int a = 0; a < 3; ++a) *out.mutable_data(static_cast<py::ssize_t>(i), j, a) = model[static_cast<std::size_t>(j)].translation[a];
      }
    }
    return out;
  }
  static std::string Shape(const py::array& a) {
    std::string s = "(";
    for (py::ssize_t d = 0; d < a.ndim(); ++d) s += (d ? ", " : "") + std::to_string(a.shape(d));
    return s + (a.ndim() == 1 ? ",)" : ")");
  }

 private:
  ImportedClip clip_;
};

// A baked .wclip, sampled by the runtime as a game samples it.
class PyWclip {
 public:
  explicit PyWclip(const std::string& path) : bytes_(ReadFileBytes(path)) {
    // The runtime reads from 16-byte-aligned memory.
    storage_.assign((bytes_.size() + 15) / 16, Block{});
    std::memcpy(storage_.data(), bytes_.data(), bytes_.size());
    const std::span<const std::byte> view(reinterpret_cast<const std::byte*>(storage_.data()), bytes_.size());
    if (std::string e = file_.Assign(view, path); !e.empty()) throw ImportError(path, "", e);
    if (std::string e = ReadEmbeddedSkeleton(file_.clip(), &skeleton_); !e.empty())
      throw ImportError(path, "", e + " (baked with --strip-skeleton: load_clip(path, skeleton_from=...) decodes it)");
    if (std::string e = base_.Build(file_.clip(), skeleton_); !e.empty()) throw ImportError(path, "", e);
    context_.Reserve(file_.clip());
  }
  double duration() const { return file_.clip().duration(); }
  double sample_rate() const { return file_.clip().sample_rate(); }
  int frame_count() const { return file_.clip().frame_count(); }
  std::vector<std::string> joint_names() const {
    std::vector<std::string> out;
    for (const Joint& j : skeleton_.joints) out.push_back(j.name);
    return out;
  }
  // Local transforms at each time: (times, joints, 10) = translation xyz, rotation xyzw, scale xyz.
  py::array_t<float> sample(py::array_t<double, py::array::forcecast> times, bool loop, int level_of_detail) {
    if (times.ndim() > 1) throw py::value_error("sample: expected a time or a 1-D array of times, got shape " + PyClip::Shape(times));
    const py::ssize_t count = times.ndim() == 0 ? 1 : times.shape(0);
    const int n = skeleton_.joint_count();
    py::array_t<float> out({static_cast<int>(count), n, 10});
    const double* t = times.data();
    for (py::ssize_t i = 0; i < count; ++i)
      if (!std::isfinite(t[i])) throw py::value_error("sample: time " + std::to_string(i) + " is not finite");
    {
      py::gil_scoped_release release;
      std::vector<Transform> pose(static_cast<std::size_t>(n));
      for (py::ssize_t i = 0; i < count; ++i) {
        SamplingJob job;
        job.clip = &file_.clip();
        job.skeleton = &skeleton_;
        job.base_pose = &base_;
        job.time = static_cast<float>(t[i]);
        job.loop = loop;
        job.level_of_detail = level_of_detail;
        job.context = &context_;
        job.output = pose;
        if (!job.Run()) throw Error("sample: the sampling job refused its inputs");
        float* row = out.mutable_data(i, 0, 0);
        for (int j = 0; j < n; ++j, row += 10) {
          const Transform& x = pose[static_cast<std::size_t>(j)];
          const float v[10] = {x.translation.x, x.translation.y, x.translation.z, x.rotation.x, x.rotation.y, x.rotation.z, x.rotation.w, x.scale.x, x.scale.y, x.scale.z};
          std::memcpy(row, v, sizeof v);
        }
      }
    }
    return out;
  }

 private:
  struct alignas(16) Block {
    std::byte bytes[16];
  };
  std::string bytes_;
  std::vector<Block> storage_;
  WaveletClipFile file_;
  Skeleton skeleton_;
  ClipBasePose base_;
  SamplingContext context_;
};

// Runs a `wavanim` command in-process: its exit code, what it wrote to stdout
// (captured through a temporary file) and its one-line error. Other Python
// threads' output to file descriptor 1 during the call lands there too.
struct CommandResult {
  int exit_code = 0;
  std::string out, error;
};

CommandResult RunCommand(const std::string& name, const std::vector<std::string>& args) {
  static const std::map<std::string, cli::Command> kCommands = {
      {"inspect", cli::Inspect},       {"convert", cli::Convert},         {"retarget", cli::Retarget},   {"compare", cli::Compare},
      {"train-prior", cli::TrainPrior}, {"eval-prior", cli::EvalPrior},   {"eval-poser", cli::EvalPoser}, {"pose", cli::Pose},
      {"bake", cli::Bake},             {"export", cli::Export},           {"eval", cli::Eval},           {"demo", cli::Demo}};
  const auto it = kCommands.find(name);
  if (it == kCommands.end()) throw py::value_error("unknown command '" + name + "'");
  CommandResult r;
  std::fflush(stdout);
  char path[] = "/tmp/wavanim-python-XXXXXX";
  const int capture = mkstemp(path);
  if (capture < 0) throw Error("cannot capture the command's output");
  unlink(path);
  const int saved = dup(1);
  dup2(capture, 1);
  try {
    r.exit_code = it->second(args);
  } catch (const UsageError& e) {
    r.exit_code = 2, r.error = e.what();
  } catch (const std::exception& e) {
    r.exit_code = 1, r.error = e.what();
  }
  std::fflush(stdout);
  dup2(saved, 1);
  close(saved);
  lseek(capture, 0, SEEK_SET);
  char buffer[65536];
  for (ssize_t n; (n = read(capture, buffer, sizeof buffer)) > 0;) r.out.append(buffer, static_cast<std::size_t>(n));
  close(capture);
  return r;
}

// The command's stdout, or its error raised: ImportError (exit 1) or ValueError (usage, exit 2).
std::string Checked(const std::string& name, const std::vector<std::string>& args) {
  CommandResult r;
  {
    py::gil_scoped_release release;
    r = RunCommand(name, args);
  }
  if (r.exit_code == 2) throw py::value_error(name + ": " + r.error);
  if (r.exit_code != 0) {
    PyErr_SetString(g_import_error, (r.error.empty() ? name + " failed" : r.error).c_str());
    throw py::error_already_set();
  }
  return r.out;
}

py::object Json(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

std::vector<std::string> Options(const py::kwargs& kwargs) {
  std::vector<std::string> args;
  for (const auto& [key, value] : kwargs) {
    std::string flag = "--" + py::str(key).cast<std::string>();
    for (char& c : flag)
      if (c == '_') c = '-';
    if (py::isinstance<py::bool_>(value)) {
      if (value.cast<bool>()) args.push_back(flag);
      continue;
    }
    if (value.is_none()) continue;
    args.push_back(flag);
    if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
      std::string joined;
      for (const auto& v : value) joined += (joined.empty() ? "" : ",") + py::str(v).cast<std::string>();
      args.push_back(joined);
    } else {
      args.push_back(py::str(value).cast<std::string>());
    }
  }
  return args;
}

std::string TempPath(const std::string& suffix) {
  char path[] = "/tmp/wavanim-python-XXXXXX";
  const int fd = mkstemp(path);
  if (fd < 0) throw Error("cannot make a temporary file");
  close(fd);
  unlink(path);
  return std::string(path) + suffix;
}

py::object ReadJsonFile(const std::string& path) {
  const std::string text = ReadFileBytes(path);
  std::filesystem::remove(path);
  return Json(text);
}

}  // namespace
}  // namespace wavanim::python

PYBIND11_MODULE(_wavanim, m) {
  using namespace wavanim;
  using namespace wavanim::python;
  m.doc() = "wavanim: wavelet animation clips, the pose prior and the poser from Python (docs/pipeline.md#python).";
  static py::exception<ImportError> import_error(m, "ImportError", PyExc_ValueError);
  g_import_error = import_error.ptr();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ImportError& e) {
      PyErr_SetString(g_import_error, e.what());
    } catch (const Error& e) {
      PyErr_SetString(g_import_error, e.what());
    }
  });

  py::class_<PyClip>(m, "Clip", "A clip as imported: skeleton and channels (metres, radians).")
      .def_property_readonly("joint_names", &PyClip::joint_names, "Joint names, parents first.")
      .def_property_readonly("parents", &PyClip::parents, "Parent index of each joint (-1: a root), int32 (joints,).")
      .def_property_readonly("rest_translations", [](const PyClip& c) { return c.rest(0); }, "Rest translations, float64 (joints, 3).")
      .def_property_readonly("rest_rotations", [](const PyClip& c) { return c.rest(1); }, "Rest rotations as quaternions x y z w, float64 (joints, 4).")
      .def_property_readonly("rest_scales", [](const PyClip& c) { return c.rest(2); }, "Rest scales, float64 (joints, 3).")
      .def_property_readonly("channel_names", &PyClip::channel_names, "'joint.tx', 'joint.rz', 'joint.qw', ... per channel.")
      .def_property("channels", &PyClip::channels, &PyClip::set_channels,
                    "Channel values, float32 (frames, channels): a copy; assigning an array of that width replaces them.")
      .def_property_readonly("sample_rate", [](const PyClip& c) { return c.imported().clip.sample_rate; })
      .def_property_readonly("frame_count", [](const PyClip& c) { return c.imported().clip.frame_count; })
      .def_property_readonly("format", [](const PyClip& c) { return std::string(SourceFormatName(c.imported().source.format)); })
      .def_property_readonly("unit", [](const PyClip& c) { return c.imported().source.unit_name; })
      .def_property_readonly("animation", [](const PyClip& c) { return c.imported().source.animation_name; })
      .def("joint_positions", &PyClip::joint_positions, py::arg("frames") = py::none(),
           "Model-space joint positions (metres), float64 (frames, joints, 3), of the given frames (all when None).")
      .def("save", [](const PyClip& c, const std::string& path) {
        py::gil_scoped_release release;
        for (const std::string& w : ExportClip(c.imported(), path)) std::fprintf(stderr, "warning: %s\n", w.c_str());
      }, py::arg("path"), "Writes the clip as BVH (.bvh) or glTF (.glb, .gltf), through a temporary file.");

  m.def("load_clip", [](const std::string& path, std::optional<std::string> take, std::optional<std::string> unit) {
    ImportOptions options;
    if (take) options.gltf_animation = *take;
    if (unit) {
      const auto parsed = ParseLengthUnit(*unit);
      if (!parsed) throw py::value_error("unit: unknown unit '" + *unit + "'");
      options.unit_in_metres = parsed->first, options.unit_name = parsed->second;
    }
    py::gil_scoped_release release;
    return PyClip(ImportClip(path, options));
  }, py::arg("path"), py::arg("take") = py::none(), py::arg("unit") = py::none(),
        "Imports a clip: .bvh, .amc, .asf, .gltf/.glb, .fbx, .dae, .acl.sjson or .wclip (decoded). take: the glTF animation\n"
        "or FBX take (name or index). Raises wavanim.ImportError (a ValueError) naming the file and place.");

  py::class_<PyWclip>(m, "Wclip", "A baked .wclip asset, sampled by the runtime as a game samples it.")
      .def(py::init<const std::string&>(), py::arg("path"))
      .def_property_readonly("duration", &PyWclip::duration)
      .def_property_readonly("sample_rate", &PyWclip::sample_rate)
      .def_property_readonly("frame_count", &PyWclip::frame_count)
      .def_property_readonly("joint_names", &PyWclip::joint_names)
      .def("sample", &PyWclip::sample, py::arg("times"), py::arg("loop") = false, py::arg("level_of_detail") = 0,
           "Local transforms at each time (seconds): float32 (times, joints, 10) = translation xyz, rotation xyzw, scale xyz.");

  m.def("run", [](const std::string& command, const std::vector<std::string>& args) {
    const CommandResult r = [&] {
      py::gil_scoped_release release;
      return RunCommand(command, args);
    }();
    return py::make_tuple(r.exit_code, r.out, r.error);
  }, py::arg("command"), py::arg("args"), "Runs a `wavanim` command in-process: (exit code, stdout, error line).");

  m.def("inspect", [](const std::string& path) { return Json(Checked("inspect", {path})); }, py::arg("path"),
        "The summary `wavanim inspect` prints, as a dict.");
  m.def("bake", [](const std::string& input, const std::string& output, const py::kwargs& kwargs) {
    const std::string report = TempPath(".json");
    std::vector<std::string> args = {input, "-o", output, "--quiet", "--report", report};
    for (const std::string& a : Options(kwargs)) args.push_back(a);
    Checked("bake", args);
    return ReadJsonFile(report);
  }, py::arg("input"), py::arg("output"),
        "Bakes a clip into a .wclip exactly as `wavanim bake INPUT -o OUTPUT` does (keyword arguments are its options,\n"
        "max_error=0.01 for --max-error 0.01, foot_ik=True for --foot-ik); returns the bake report.");
  m.def("evaluate", [](const std::string& original, const std::string& wclip, const py::kwargs& kwargs) {
    std::vector<std::string> args = {original, wclip};
    for (const std::string& a : Options(kwargs)) args.push_back(a);
    return Json(Checked("eval", args));
  }, py::arg("original"), py::arg("wclip"), "The metrics of a .wclip against its original (`wavanim eval ORIGINAL WCLIP`), as a dict.");
  m.def("retarget", [](const std::string& input, const std::string& onto, const std::string& output, const py::kwargs& kwargs) {
    std::vector<std::string> args = {input, "--onto", onto, "-o", output, "--quiet"};
    for (const std::string& a : Options(kwargs)) args.push_back(a);
    Checked("retarget", args);
  }, py::arg("input"), py::arg("onto"), py::arg("output"), "`wavanim retarget INPUT --onto ONTO -o OUTPUT`.");
  m.def("train_prior", [](const std::vector<std::string>& inputs, const std::string& output, const py::kwargs& kwargs) {
    const std::string report = TempPath(".json");
    std::vector<std::string> args = inputs;
    for (const std::string& a : {std::string("-o"), output, std::string("--quiet"), std::string("--report"), report}) args.push_back(a);
    for (const std::string& a : Options(kwargs)) args.push_back(a);
    Checked("train-prior", args);
    return ReadJsonFile(report);
  }, py::arg("inputs"), py::arg("output"), "`wavanim train-prior INPUTS -o OUTPUT` (its options as keywords); returns the report.");
  m.def("eval_prior", [](const std::string& prior, const std::vector<std::string>& inputs) {
    std::vector<std::string> args = {prior};
    for (const std::string& i : inputs) args.push_back(i);
    args.push_back("--json");
    return Json(Checked("eval-prior", args));
  }, py::arg("prior"), py::arg("inputs"), "Per-subject log-likelihoods (`wavanim eval-prior --json`), as a dict.");
  m.def("pose", [](const std::string& skeleton, const py::dict& constraints, const py::kwargs& kwargs) {
    const std::string file = TempPath(".json"), out = TempPath(".json");
    {
      const std::string text = py::module_::import("json").attr("dumps")(constraints).cast<std::string>();
      std::FILE* f = std::fopen(file.c_str(), "wb");
      if (!f) throw Error("cannot write the constraint file");
      std::fwrite(text.data(), 1, text.size(), f);
      std::fclose(f);
    }
    std::vector<std::string> args = {"--skeleton", skeleton, "--constraints", file, "-o", out};
    for (const std::string& a : Options(kwargs)) args.push_back(a);
    try {
      Checked("pose", args);
    } catch (...) {
      std::filesystem::remove(file);
      throw;
    }
    std::filesystem::remove(file);
    return ReadJsonFile(out);
  }, py::arg("skeleton"), py::arg("constraints"),
        "One MAP solve (`wavanim pose`): constraints as the JSON file's dict (docs/poser.md#constraint-files);\n"
        "prior=PATH or 'none'; returns the solution (channel values and solver status).");
}
