#pragma once
// Synthetic bench and dyno logs (`wedgeshift synth-log SPEC.yaml --out DIR`): the model run at
// stated true parameters, sampled at a logger's rate with time jitter, Gaussian noise of
// stated σ, 1 % spikes, a sensor offset, a gap, foreign column names and units, ';' separators
// with decimal commas, and the mapping file that maps them back. The logs the fits in
// data/fits/ are tested on (data/logs/) are written by this. Spec:
//
//   scenario: ../scenarios/f_bench_slope_a.yaml   # relative to the spec
//   truth: {bench.actuator.clutch.mu_k: 0.11}     # the true parameters (dotted names)
//   seed: 1
//   sample_rate_Hz: 1000
//   jitter_s: 5.0e-5           # σ of the sampling instants (the stamps record them exactly)
//   spike_fraction: 0.01       # share of samples of a `spikes: true` column hit by a spike
//   spike_size: 10             # spike amplitude in units of that column's σ
//   spike_sign: both           # both (random sign) or positive (glitches one way)
//   separator: ";"             # ";" (decimal commas) or ","
//   mapping: bench_mapping.yaml
//   time: {column: "Zeit [ms]", scale: 1.0e-3}   # model = raw × scale
//   columns:
//     - {signal: current_cmd_A, column: "I_soll [mA]", scale: 1.0e-3, resolution: 1}
//     - {signal: F_n_N, column: "Kraft [kN]", scale: 1000, sigma: 15, offset: 25, spikes: true}
//   logs:
//     - name: bench_a_100rpm
//       set: {bench.plate_speed: 100}             # per-log scenario overrides
//       t_end_s: 1.5
//       start_s: 0                                # first logged time (the model runs from 0)
//       gap: {signal: F_n_N, start_s: 0.8, end_s: 0.85}   # cells left empty
//       offsets: {F_n_N: 25}                      # this log's sensor offsets (added to `offset`)
//
// `offset` is the sensor's offset in the model signal's unit (the mapping file does not know
// it: a fit finds it as offset.<signal>); `resolution` rounds the raw value (an ADC step).
#include <string>
#include <vector>

namespace wedgeshift {

struct SynthLogSummary {
  std::vector<std::string> files;  // logs and mapping written
  std::vector<std::size_t> rows;   // rows of each log
};

// Throws InputError naming the spec file and key.
SynthLogSummary WriteSynthLogs(const std::string& spec_file, const std::string& out_dir);

}  // namespace wedgeshift
