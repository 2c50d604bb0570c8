# One square tile of the 2.5D elevation map (paper Sec. 3, M_2.5D): size x size cells whose first
# cell is (x0, y0) of the map grid. Cell (x, y) covers [x, x+1) * resolution_m by
# [y, y+1) * resolution_m in the map frame (haptic_exploration::CellIndex).
# Every array is row-major (y, then x) and holds size*size entries (rgb: 3 * size*size), or is
# empty when the sender does not carry that layer. NaN marks a cell without data.

int32 x0
int32 y0
uint16 size

float32[] elevation_m          # cell height in the map frame, NaN = unobserved
float32[] variance_m2          # elevation variance
uint8[] rgb                    # r, g, b per cell (0 when unobserved)
float32[] p_geom               # geometric obstacle indicator (eq. 5-6), 1 = step >= t_trav
float32[] traversability       # fused traversability (eq. 4), [0, 1]
float32[] predicted_force_n    # GP predicted push-through force (eq. 12), NaN = not predicted
float32[] entropy_nat          # GP differential entropy (eq. 13), NaN = not predicted
float32[] haptic_force_n       # Kalman-fused measured force (eq. 9), NaN = never touched
float32[] haptic_variance_n2   # its variance
