#pragma once
// Attributes of Eigen type on bound structs: read as a float64 copy (a NumPy view into a struct that
// a settings object copies away would dangle), written through arrays.hpp's checks so that a bad
// shape is a ValueError naming the attribute.

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>

#include "arrays.hpp"

namespace cfmpc_python {

template <class PyClass, class C, class Scalar, int Rows, int Cols>
void defArray(PyClass& cls, const char* name, Eigen::Matrix<Scalar, Rows, Cols> C::*member, const char* doc = "") {
  using Value = Eigen::Matrix<Scalar, Rows, Cols>;
  cls.def_property(
      name, [member](const C& self) -> Value { return self.*member; },
      [member, name](C& self, py::handle value) {
        if constexpr (Cols == 1)
          self.*member = toVector(value, name, Rows);
        else
          self.*member = toMatrix(value, name, Rows, Cols);
      },
      doc);
}

}  // namespace cfmpc_python
