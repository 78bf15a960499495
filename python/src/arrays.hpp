#pragma once
// NumPy arguments as Eigen values, checked. pybind11's own Eigen caster rejects a bad shape with a
// TypeError that lists the overloads; an argument named in a ValueError, with the shape it should
// have, is what a caller can act on. Everything is copied (the vectors are a few dozen doubles),
// which also takes any memory order and any dtype NumPy can cast to float64.

#include <Eigen/Core>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

namespace cfmpc_python {

namespace py = pybind11;

// A 1-D array of `size` float64 (size < 0: any size); throws py::value_error naming `name`.
Eigen::VectorXd toVector(py::handle value, const char* name, Eigen::Index size);
// A 2-D array of rows x cols (a negative size: any); throws py::value_error naming `name`.
Eigen::MatrixXd toMatrix(py::handle value, const char* name, Eigen::Index rows, Eigen::Index cols);
Eigen::Vector3d toVector3(py::handle value, const char* name);
Eigen::Matrix3d toMatrix3(py::handle value, const char* name);
// The rows of a 2-D array (count x size; count < 0: any), as the solver's node vectors.
std::vector<Eigen::VectorXd> toRows(py::handle value, const char* name, Eigen::Index count, Eigen::Index size);
// Stacked node vectors as one (count x size) array.
py::array_t<double> stackRows(const std::vector<Eigen::VectorXd>& rows);

// Throws py::value_error unless every entry is finite: the dynamics kernels have no status to
// report a NaN with, and would return one.
void requireFinite(const Eigen::Ref<const Eigen::MatrixXd>& value, const char* name);

}  // namespace cfmpc_python
