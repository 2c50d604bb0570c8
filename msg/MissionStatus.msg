# What the explorer is doing and how far the mission got (published on every decision).

Header header
string mode               # idle, geometric, obstacle, prediction, finished, paused (Alg. 2)
string reflex             # none, approach, sample, back_off, push (Sec. 4 reflexes)
string reason             # why the last decision was taken, or why the mission finished
bool running              # false before start, when paused, stopped or finished
bool finished
float64 mission_time_s    # time since start, sim or wall time as the node runs
float64 explored_area_m2  # observed floor area
uint32 haptic_samples     # bumper samples taken so far
uint32 candidate_goals    # goals considered in the last decision
