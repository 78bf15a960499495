#include "arrays.hpp"

#include <sstream>

namespace cfmpc_python {

namespace {

std::string shapeOf(const py::array& array) {
  std::ostringstream out;
  out << "(";
  for (py::ssize_t i = 0; i < array.ndim(); ++i) out << (i ? ", " : "") << array.shape(i);
  out << (array.ndim() == 1 ? ",)" : ")");
  return out.str();
}

std::string expected(Eigen::Index size) { return size < 0 ? "n" : std::to_string(size); }

using DoubleArray = py::array_t<double, py::array::forcecast | py::array::f_style>;

DoubleArray asDoubles(py::handle value, const char* name) {
  if (value.is_none()) throw py::value_error(std::string(name) + ": expected an array of numbers, got None");
  DoubleArray array = DoubleArray::ensure(value);
  if (!array) {
    PyErr_Clear();
    throw py::value_error(std::string(name) + ": expected an array of numbers convertible to float64, got " +
                          std::string(py::str(py::type::handle_of(value).attr("__name__"))));
  }
  return array;
}

}  // namespace

Eigen::VectorXd toVector(py::handle value, const char* name, Eigen::Index size) {
  const DoubleArray array = asDoubles(value, name);
  if (array.ndim() != 1 || (size >= 0 && array.shape(0) != size))
    throw py::value_error(std::string(name) + ": expected shape (" + expected(size) + ",), got " + shapeOf(array));
  return Eigen::Map<const Eigen::VectorXd>(array.data(), array.shape(0));
}

Eigen::MatrixXd toMatrix(py::handle value, const char* name, Eigen::Index rows, Eigen::Index cols) {
  const DoubleArray array = asDoubles(value, name);
  if (array.ndim() != 2 || (rows >= 0 && array.shape(0) != rows) || (cols >= 0 && array.shape(1) != cols))
    throw py::value_error(std::string(name) + ": expected shape (" + expected(rows) + ", " + expected(cols) +
                          "), got " + shapeOf(array));
  // f_style above: the array is column-major, as Eigen's default.
  return Eigen::Map<const Eigen::MatrixXd>(array.data(), array.shape(0), array.shape(1));
}

Eigen::Vector3d toVector3(py::handle value, const char* name) { return toVector(value, name, 3); }

Eigen::Matrix3d toMatrix3(py::handle value, const char* name) { return toMatrix(value, name, 3, 3); }

std::vector<Eigen::VectorXd> toRows(py::handle value, const char* name, Eigen::Index count, Eigen::Index size) {
  const Eigen::MatrixXd matrix = toMatrix(value, name, count, size);
  std::vector<Eigen::VectorXd> rows(static_cast<size_t>(matrix.rows()));
  for (Eigen::Index i = 0; i < matrix.rows(); ++i) rows[static_cast<size_t>(i)] = matrix.row(i).transpose();
  return rows;
}

py::array_t<double> stackRows(const std::vector<Eigen::VectorXd>& rows) {
  const py::ssize_t cols = rows.empty() ? 0 : rows.front().size();
  py::array_t<double> out({static_cast<py::ssize_t>(rows.size()), cols});
  auto view = out.mutable_unchecked<2>();
  for (size_t i = 0; i < rows.size(); ++i)
    for (py::ssize_t j = 0; j < cols; ++j) view(static_cast<py::ssize_t>(i), j) = j < rows[i].size() ? rows[i](j) : 0.0;
  return out;
}

void requireFinite(const Eigen::Ref<const Eigen::MatrixXd>& value, const char* name) {
  if (!value.allFinite()) throw py::value_error(std::string(name) + ": contains NaN or infinity");
}

}  // namespace cfmpc_python
