// The [sensors] table of a model file: the sensor parameters that belong with the model's values
// (y_measured = gain y_model(t - delay) + offset of a channel; a file's clock offset), so that a
// fitted model file (`identify --out-model`) predicts by itself what the fit predicted:
//   [sensors]
//   "z.delay" = 0.0041      # s
//   "z.offset" = -0.0012    # in z's unit
//   "camera.clock" = 0.3    # s: the clock of camera.csv in --trace daq.csv+camera.csv
// Every rig's model-file reader accepts the table (AcceptSensorsTable); the trace commands read
// it (ReadModelSensors) as --sensors values that a --sensors option overrides.
#pragma once

#include <map>
#include <string>

namespace maglev {

class TomlSection;

// Marks the optional [sensors] table of `root` as read (ReadModelSensors checks its keys).
void AcceptSensorsTable(TomlSection& root);

// The [sensors] table of the model file `path` (empty if it has none). InputError naming the
// file, the line and the key for a key that is not <channel>.gain|offset|delay or <file>.clock,
// or a value that is not a finite number.
std::map<std::string, double> ReadModelSensors(const std::string& path);

// The [sensors] table's text for `sensors` (each value to the digits that read it back exactly),
// "" for none.
std::string FormatSensorsTable(const std::map<std::string, double>& sensors);

}  // namespace maglev
