#include "arrays.hpp"

#include <pybind11/stl.h>

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string_view>
#include <type_traits>

#include "io/common/csv.hpp"
#include "kernel/error.hpp"

namespace icetraj::python {

namespace {

std::string shapeText(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) s += (d ? ", " : "") + std::to_string(a.shape(d));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

std::string shapeText(std::initializer_list<py::ssize_t> shape) {
  std::string s = "(";
  const char* names[] = {"n", "m", "k"};
  int free = 0;
  for (const py::ssize_t e : shape) {
    s += s.size() > 1 ? ", " : "";
    s += e == kAny ? names[std::min(free++, 2)] : std::to_string(e);
  }
  return s + (shape.size() == 1 ? ",)" : ")");
}

std::string dtypeText(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

void checkShape(const py::array& a, const std::string& arg, std::initializer_list<py::ssize_t> shape) {
  bool ok = a.ndim() == py::ssize_t(shape.size());
  py::ssize_t d = 0;
  for (const py::ssize_t e : shape) {
    ok = ok && (e == kAny || a.shape(d) == e);
    ++d;
  }
  if (!ok) throw InputError(arg + ": expected shape " + shapeText(shape) + ", got " + shapeText(a));
}

void checkContiguous(const py::array& a, const std::string& arg) {
  if (!(a.flags() & py::array::c_style))
    throw InputError(arg + ": the array is not C-contiguous (a slice or a transpose of another); pass "
                           "np.ascontiguousarray(" + arg + ")");
  if (!(a.flags() & py::detail::npy_api::NPY_ARRAY_ALIGNED_))
    throw InputError(arg + ": the array's values are not aligned in memory (a view at an odd offset); pass " + arg +
                     ".copy()");
}

/// Element i of an integer array of `kind` ('i' or 'u') and `size` bytes, widened.
template <class Wide>
Wide element(const void* data, py::ssize_t i, int size) {
  switch (size) {
    case 1: return Wide(static_cast<const std::conditional_t<std::is_signed_v<Wide>, std::int8_t, std::uint8_t>*>(data)[i]);
    case 2: return Wide(static_cast<const std::conditional_t<std::is_signed_v<Wide>, std::int16_t, std::uint16_t>*>(data)[i]);
    case 4: return Wide(static_cast<const std::conditional_t<std::is_signed_v<Wide>, std::int32_t, std::uint32_t>*>(data)[i]);
    default: return Wide(static_cast<const std::conditional_t<std::is_signed_v<Wide>, std::int64_t, std::uint64_t>*>(data)[i]);
  }
}

template <class T, class Wide>
void convert(const py::array& a, const std::string& arg, std::vector<T>& out) {
  const int size = int(a.itemsize());
  out.resize(std::size_t(a.size()));
  for (py::ssize_t i = 0; i < a.size(); ++i) {
    const Wide v = element<Wide>(a.data(), i, size);
    if (v > Wide(std::numeric_limits<T>::max()) || (std::is_signed_v<Wide> && v < Wide(std::numeric_limits<T>::min())))
      throw InputError(arg + "[" + std::to_string(i) + "] = " + std::to_string(v) + ": out of the range of " +
                       (sizeof(T) == 4 ? "int32" : "int64"));
    out[std::size_t(i)] = T(v);
  }
}

}  // namespace

std::span<const double> doublesIn(const py::array& a, const std::string& arg, std::initializer_list<py::ssize_t> shape) {
  if (!py::isinstance<py::array_t<double>>(a))  // (numpy's equivalence: native byte order float64)
    throw InputError(arg + ": expected a float64 array, got " + dtypeText(a) + " (np.asarray(" + arg +
                     ", dtype=np.float64) converts it)");
  checkShape(a, arg, shape);
  checkContiguous(a, arg);
  return {static_cast<const double*>(a.data()), std::size_t(a.size())};
}

template <class T>
Indices<T> indicesIn(const py::array& a, const std::string& arg) {
  const char kind = a.dtype().kind();
  if (kind != 'i' && kind != 'u') throw InputError(arg + ": expected an array of integers, got " + dtypeText(a));
  checkShape(a, arg, {kAny});
  checkContiguous(a, arg);
  Indices<T> r;
  if (py::isinstance<py::array_t<T>>(a)) {
    r.values = {static_cast<const T*>(a.data()), std::size_t(a.size())};
    return r;
  }
  if (kind == 'i')
    convert<T, std::int64_t>(a, arg, r.keep);
  else
    convert<T, std::uint64_t>(a, arg, r.keep);
  r.values = r.keep;
  return r;
}
template Indices<std::int32_t> indicesIn<std::int32_t>(const py::array&, const std::string&);
template Indices<std::int64_t> indicesIn<std::int64_t>(const py::array&, const std::string&);

py::array_t<double> newDoubles(std::initializer_list<py::ssize_t> shape, std::span<double>& values) {
  py::array_t<double> a{std::vector<py::ssize_t>(shape)};
  values = {a.mutable_data(), std::size_t(a.size())};
  return a;
}

py::tuple csvTable(const std::string& text, const std::string& what) {
  std::vector<std::string> names, fields;
  std::vector<double> values;
  std::size_t rows = 0, pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const std::string_view line(text.data() + pos, end - pos);
    pos = end + 1;
    if (names.empty()) {
      names = io::splitCsvLine(line);
      continue;
    }
    io::splitCsvLine(line, fields);
    ICETRAJ_CHECK(fields.size() == names.size(), what + ": a row of " + std::to_string(fields.size()) + " fields");
    for (const std::string& f : fields) {
      char* e = nullptr;
      values.push_back(std::strtod(f.c_str(), &e));  // the shortest text that reads back: the same bits
      ICETRAJ_CHECK(e != f.c_str() && *e == '\0', what + ": not a number: " + f);
    }
    ++rows;
  }
  std::span<double> out;
  py::array_t<double> table = newDoubles({py::ssize_t(rows), py::ssize_t(names.size())}, out);
  std::copy(values.begin(), values.end(), out.begin());
  return py::make_tuple(names, table);
}

}  // namespace icetraj::python
