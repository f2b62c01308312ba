// wavanim simulate-sensors: virtual body-worn sensors read from a clip -> CSV.
#include <cstdio>

#include "arguments.h"
#include "commands.h"
#include "synthesis_inputs.h"
#include "wavanim/base/atomic_file.h"
#include "wavanim/bake/import/import.h"

namespace wavanim::cli {

int SimulateSensorsCommand(const std::vector<std::string>& argv) {
  std::set<std::string> valued = kImportOptionNames;
  valued.insert(kSensorOptionNames.begin(), kSensorOptionNames.end());
  valued.insert({"output", "write-layout"});
  const Arguments args(argv, valued, {});
  if (args.help()) {
    std::printf(
        "usage: wavanim simulate-sensors CLIP -o S.csv [--layout L.json] [--rate 100] [--output-rate 60] [--noise 1]\n"
        "                                [--seed N] [--write-layout L.json]\n\n"
        "Reads virtual sensors rigidly mounted on the clip's bones: accelerometers (specific force in the sensor\n"
        "frame, f = R^T (a - g)), gyroscopes and 6-DOF trackers, through the device model of docs/synthesis.md\n"
        "(range, quantisation, noise, bias, misalignment, packet jitter and losses, the paper's constant-rate\n"
        "buffer). Writes CSV: time in seconds, then one column per '<sensor>.<axis>'. --write-layout writes the\n"
        "layout used (the default one, to edit).\n\n%s\n%s",
        kSensorOptionsHelp, kImportOptionsHelp);
    return 0;
  }
  if (args.positional().size() != 1) throw UsageError("expected exactly one CLIP");
  const auto output = args.value("output");
  if (!output) throw UsageError("missing -o S.csv");
  const ImportedClip clip = ImportClip(args.positional()[0], ImportOptionsFrom(args));
  const SensorLayout layout = SensorLayoutFrom(args, *clip.clip.skeleton);
  const SensorStream stream = SimulateSensors(clip.clip, layout, DeviceModelFrom(args));
  OutputSet outputs;
  outputs.Add(*output, SensorCsvText(stream));
  if (const auto path = args.value("write-layout")) outputs.Add(*path, SensorLayoutJson(layout));
  outputs.Commit();
  std::fprintf(stderr, "%d frames of %zu sensors (%d channels) at %.4g Hz -> %s\n", stream.frame_count(), layout.sensors.size(),
               stream.channel_count(), stream.rate(), output->c_str());
  return 0;
}

}  // namespace wavanim::cli
