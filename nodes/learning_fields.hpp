#pragma once
// Field lists of the learning module's config structs (YAML keys of config/force_learner.yaml).

#include "haptic_exploration/learning/appearance_descriptor.hpp"
#include "haptic_exploration/learning/force_predictor.hpp"
#include "haptic_exploration/learning/training_set.hpp"
#include "parameters.hpp"

namespace haptic_exploration {

template <class V>
void visitFields(V& v, GaussianProcessParams& p) {
  v("noise_variance", p.noise_variance);
  v("signal_stddev", p.signal_stddev);
  v("lengthscale", p.lengthscale);
}

template <class V>
void visitFields(V& v, ForcePredictorParams& p) {
  v.enumeration("descriptor", p.descriptor,
                {{"ab", DescriptorKind::kAb}, {"hist", DescriptorKind::kHistogram}});
  visitNamespace(v, "gp", p.gp);
  v("traversable_force_N", p.traversable_force_N);
  v("entropy_threshold_nat", p.entropy_threshold_nat);
  v("descriptor_quantum", p.descriptor_quantum);
}

template <class V>
void visitFields(V& v, HistogramDescriptorParams& p) {
  v("radius_m", p.radius_m);
  v("cell_size_m", p.cell_size_m);
}

}  // namespace haptic_exploration
