// libterrain's first sources arrive with the terrain issue.
namespace sekiryu::terrain {
int library_version() { return 1; }
}  // namespace sekiryu::terrain
