// The simulated check behind an identification's remedy "also measure X": would a channel the
// traces lack remove the null directions of the measured data? At the optimum, the weighted
// Jacobian rows of the measured samples are compared, by their null directions
// (uncertainty.h, NullDirections), with those rows plus the rows of one unmeasured channel as
// if it were sampled with noise 1 % of its peak.
#pragma once

#include <functional>
#include <string>
#include <vector>


namespace maglev::identify {

// A measurable output of the rig that no trace measures.
struct UnmeasuredChannel {
  std::string name;
  size_t output = 0;  // index into the rig's outputs
};

class MissingChannelCheck {
 public:
  // P free parameters; `missing`: the model's channels that no trace measures.
  MissingChannelCheck(size_t P, std::vector<UnmeasuredChannel> missing);

  const std::vector<UnmeasuredChannel>& missing() const { return missing_; }
  // Whether there is anything to check (a channel is missing); if not, the Add* calls do
  // nothing and the caller need not integrate sensitivities for them.
  bool Needed() const { return !missing_.empty(); }

  // A measured channel of `samples` samples with noise sd `sigma`: row(k) points to the P
  // sensitivities of sample k (a thinned copy of long channels suffices for the rank).
  void AddMeasured(size_t samples, double sigma, const std::function<const double*(size_t k)>& row);
  // Unmeasured channel `c` (index into `missing`) over `rows` trace rows: value(r) is the
  // model's output there and row(r) its P sensitivities.
  void AddMissing(size_t c, size_t rows, const std::function<double(size_t r)>& value,
                  const std::function<const double*(size_t r)>& row);

  // The unmeasured channels that would remove at least one null direction.
  std::vector<std::string> Resolving(double rank_tolerance) const;
  // The remedy's clause for `resolving` (from Resolving): "; or also measure X or Y (a simulated
  // check ...)", else "; or also measure" every missing channel, or "" if none is missing.
  std::string Remedy(const std::vector<std::string>& resolving) const;

 private:
  size_t P_;
  std::vector<UnmeasuredChannel> missing_;
  std::vector<double> measured_;               // row-major, P per row
  std::vector<std::vector<double>> candidate_;  // per missing channel
};

}  // namespace maglev::identify
