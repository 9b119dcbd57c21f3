// The Python module dmg: scenes, C-space grids and batched validity checks (docs/python.md).
#include "bindings.hpp"

PYBIND11_MODULE(dmg, m) {
  m.doc() = "dmg: SE(2) C-space grids and validity checks of planar robots (docs/python.md)";
  dmg::python::bindScenes(m);
  dmg::python::bindGrids(m);
  dmg::python::bindChecks(m);
  dmg::python::bindPlanning(m);
  dmg::python::bindLive(m);
  dmg::python::bindArms(m);
}
