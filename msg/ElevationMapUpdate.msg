# The tiles of the elevation map that changed since the previous update (or all of them when
# `full`), so a 100 m x 100 m map crosses the network a few tiles at a time.
# A receiver applies the tiles in order; when `sequence` skips a number it has missed an update
# and keeps its (stale) tiles until the next full update, which the sender publishes periodically
# and whenever a new subscriber connects.

Header header            # frame_id = map frame; stamp = newest cloud fused into these tiles
float64 resolution_m     # cell size d_nu [m] (Table 3: 0.05)
uint16 tile_size         # cells per tile side
uint32 sequence          # +1 per published update
bool full                # true: the tiles are the whole map; drop every tile not in this message
ElevationTile[] tiles
