#pragma once
// Field lists of the exploration facade's config structs (YAML keys of config/explorer.yaml).

#include "haptic_exploration/exploration/explorer.hpp"
#include "haptic_fields.hpp"
#include "learning_fields.hpp"
#include "map_fields.hpp"
#include "parameters.hpp"

namespace haptic_exploration {

template <class V>
void visitFields(V& v, ObstacleDistanceParams& p) {
  v("robot_radius_m", p.robot_radius_m);
  v("penalty_weight", p.penalty_weight);
  v("penalty_range_m", p.penalty_range_m);
  v("unknown_is_obstacle", p.unknown_is_obstacle);
}

template <class V>
void visitFields(V& v, InformationGainParams& p) {
  v("sensor_range_m", p.sensor_range_m);
  v("camera_height_m", p.camera_height_m);
  v("resolution_m", p.resolution_m);
}

template <class V>
void visitFields(V& v, TerrainModelParams& p) {
  visitNamespace(v, "map", p.map);
  visitNamespace(v, "geometry", p.geometry);
  visitNamespace(v, "distance", p.distance);
  visitNamespace(v, "haptic", p.haptic);
  visitNamespace(v, "predictor", p.predictor);
  visitNamespace(v, "histogram", p.histogram);
  visitNamespace(v, "information_gain", p.information_gain);
  v("learning_enabled", p.learning_enabled);
  v("max_training_force_N", p.max_training_force_N);
  v("window_margin_m", p.window_margin_m);
}

template <class V>
void visitFields(V& v, ExplorationStrategyParams& p) {
  v("prediction_entropy_threshold_nat", p.prediction_entropy_threshold_nat);
  v("cluster_radius_m", p.cluster_radius_m);
  v("min_cluster_size", p.min_cluster_size);
  v("prediction_goal_clearance_m", p.prediction_goal_clearance_m);
  v("blacklist_duration_s", p.blacklist_duration_s);
  v("blacklist_radius_m", p.blacklist_radius_m);
  v("progress_timeout_s", p.progress_timeout_s);
  v("min_progress_m", p.min_progress_m);
  v("min_goal_distance_m", p.min_goal_distance_m);
  v("max_reported_candidates", p.max_reported_candidates);
  visitNamespace(v, "information_gain", p.information_gain);
}

template <class V>
void visitFields(V& v, ReflexParams& p) {
  v("obstacle_approach_distance_m", p.obstacle_approach_distance_m);
  v("push_timeout_s", p.push_timeout_s);
  v("traversable_force_n", p.traversable_force_n);
  v("sampling_duration_s", p.sampling_duration_s);
  v("backoff_duration_s", p.backoff_duration_s);
  v("push_speed_mps", p.push_speed_mps);
  v("sampling_speed_mps", p.sampling_speed_mps);
  v("backoff_speed_mps", p.backoff_speed_mps);
}

template <class V>
void visitFields(V& v, PathFollowerParams& p) {
  v("max_linear_mps", p.max_linear_mps);
  v("max_angular_rps", p.max_angular_rps);
  v("turn_in_place_threshold_rad", p.turn_in_place_threshold_rad);
  v("lookahead_m", p.lookahead_m);
  v("goal_tolerance_m", p.goal_tolerance_m);
  v("heading_gain_per_s", p.heading_gain_per_s);
  v("slowdown_distance_m", p.slowdown_distance_m);
}

template <class V>
void visitFields(V& v, ExplorerParams& p) {
  visitNamespace(v, "terrain", p.terrain);
  visitNamespace(v, "strategy", p.strategy);
  visitNamespace(v, "reflexes", p.reflexes);
  visitNamespace(v, "follower", p.follower);
  v("replan_period_s", p.replan_period_s);
  v("contact_force_N", p.contact_force_N);
  v("escape_radius_m", p.escape_radius_m);
  v("obstacle_lookahead_m", p.obstacle_lookahead_m);
  v("min_information_gain", p.min_information_gain);
  v("max_explore_distance_m", p.max_explore_distance_m);
  v("max_goal_commitment_s", p.max_goal_commitment_s);
  v("finish_when_only_blacklisted_s", p.finish_when_only_blacklisted_s);
  v("blocked_turn_rate_rps", p.blocked_turn_rate_rps);
  v("look_around_rate_rps", p.look_around_rate_rps);
}

}  // namespace haptic_exploration
