# libterrain (DTM -> particle models) lands with the terrain issue; see README.md.
