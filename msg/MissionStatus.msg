# What the explorer is doing and how far the mission got (published at the control rate).

Header header
string state              # running, paused, finished, stopped (Explorer state)
string reason             # last decision (Alg. 2): explore, probe_init, probe_entropy, finished, blocked
string reflex             # follow_path, push_through, sampling, backing_off (Sec. 5.1 reflexes)
string detail             # the decision's explanation in words, with its goal (map x, y [m], I_predict or I_model, path cost)
bool running
bool finished
bool has_goal
float64 mission_time_s    # since the node started or was reset (sim or wall time as the node runs)
float64 explored_area_m2  # observed floor area
uint32 haptic_samples     # bumper readings fused into the haptic model
uint32 haptic_cells       # cells with haptic ground truth
uint32 training_samples   # training cells (eq. 11); the GP holds one sample per distinct descriptor
uint32 decisions          # goal decisions taken
uint32 samplings          # times the sampling reflex triggered
uint32 candidate_goals    # candidates of the last decision
bool camera_alive         # false: no cloud for camera_timeout_s (wall): the robot stands still
bool bumper_alive         # false: no bumper force for bumper_timeout_s (wall): learning pauses
float64 camera_silent_s   # wall time since the last cloud [s]
float64 bumper_silent_s   # wall time since the last bumper force [s]
