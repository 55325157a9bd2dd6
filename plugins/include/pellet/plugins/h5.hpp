#pragma once
/// @file h5.hpp
/// A thin RAII layer over the HDF5 C API: just what pellet's files need (fixed-size datasets
/// of numbers and 3-vectors, string and number attributes, groups).

#include "pellet/engine/vec3.hpp"

#include <hdf5.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace pellet::h5 {

class Handle {
public:
    Handle() = default;
    Handle(hid_t id, herr_t (*close)(hid_t)) : mId(id), mClose(close) {}
    Handle(Handle&& o) noexcept : mId(o.mId), mClose(o.mClose) { o.mId = -1; }
    Handle& operator=(Handle&& o) noexcept
    {
        reset();
        mId = o.mId;
        mClose = o.mClose;
        o.mId = -1;
        return *this;
    }
    ~Handle() { reset(); }
    void reset()
    {
        if (mId >= 0 && mClose) mClose(mId);
        mId = -1;
    }
    hid_t id() const { return mId; }
    operator hid_t() const { return mId; }
    /// Gives up the id without closing it.
    hid_t release()
    {
        const hid_t id = mId;
        mId = -1;
        return id;
    }

private:
    hid_t mId = -1;
    herr_t (*mClose)(hid_t) = nullptr;
};

inline hid_t check(hid_t id, const std::string& what)
{
    if (id >= 0) return id;
    const bool writing = what.rfind("write", 0) == 0 || what.rfind("create", 0) == 0;
    throw std::runtime_error("HDF5: cannot " + what +
                             (writing ? " (the disk is full, a file-size limit was reached, or the file is not "
                                        "writable)"
                                      : ""));
}

/// Silences HDF5's own error printing; pellet reports errors itself.
inline void quiet() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

inline Handle createFile(const std::string& path)
{
    quiet();
    return {check(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "create " + path), H5Fclose};
}
/// Flushes and closes a file written by pellet, checking both: HDF5 keeps written data in its
/// cache, so a full disk or a file-size limit may show only here. Throws; the handle is closed
/// (or given up) either way.
inline void closeFile(Handle& file, const std::string& path)
{
    const herr_t flushed = H5Fflush(file, H5F_SCOPE_GLOBAL);
    const herr_t closed = H5Fclose(file.release());
    if (flushed < 0 || closed < 0)
        throw std::runtime_error("cannot write " + path +
                                 ": the disk is full, a file-size limit was reached, or the "
                                 "file is not writable");
}
inline Handle openFile(const std::string& path)
{
    quiet();
    return {check(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "open " + path), H5Fclose};
}
inline Handle createGroup(hid_t parent, const std::string& name)
{
    return {check(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create group " + name),
            H5Gclose};
}
inline Handle openGroup(hid_t parent, const std::string& name)
{
    return {check(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), "open group " + name), H5Gclose};
}
inline bool exists(hid_t parent, const std::string& name) { return H5Lexists(parent, name.c_str(), H5P_DEFAULT) > 0; }

template <class T> hid_t nativeType();
template <> inline hid_t nativeType<double>() { return H5T_NATIVE_DOUBLE; }
template <> inline hid_t nativeType<std::uint32_t>() { return H5T_NATIVE_UINT32; }
template <> inline hid_t nativeType<std::uint64_t>() { return H5T_NATIVE_UINT64; }
template <> inline hid_t nativeType<std::uint16_t>() { return H5T_NATIVE_UINT16; }
template <> inline hid_t nativeType<std::uint8_t>() { return H5T_NATIVE_UINT8; }
template <> inline hid_t nativeType<std::int64_t>() { return H5T_NATIVE_INT64; }

/// Writes a dataset of rows x cols values (cols = 1: one dimension).
template <class T> void write(hid_t parent, const std::string& name, const T* data, hsize_t rows, hsize_t cols = 1)
{
    const hsize_t dims[2] = {rows, cols};
    Handle space(check(H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr), "create space"), H5Sclose);
    Handle plist(check(H5Pcreate(H5P_DATASET_CREATE), "create plist"), H5Pclose);
    if (rows * cols > 4096) { // compress large columns; chunks of whole rows
        const hsize_t chunk[2] = {std::min<hsize_t>(rows, 65536), cols};
        H5Pset_chunk(plist, cols == 1 ? 1 : 2, chunk);
        H5Pset_deflate(plist, 1);
    }
    Handle set(check(H5Dcreate2(parent, name.c_str(), nativeType<T>(), space, H5P_DEFAULT, plist, H5P_DEFAULT),
                     "create dataset " + name),
               H5Dclose);
    if (rows * cols > 0) check(H5Dwrite(set, nativeType<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write " + name);
}
template <class T> void write(hid_t parent, const std::string& name, const std::vector<T>& v)
{
    write(parent, name, v.data(), v.size());
}
inline void write(hid_t parent, const std::string& name, const std::vector<Vec3>& v)
{
    static_assert(sizeof(Vec3) == 3 * sizeof(double));
    write(parent, name, reinterpret_cast<const double*>(v.data()), v.size(), 3);
}

/// The shape of a dataset: {rows, cols}; cols = 1 for one dimension.
inline std::pair<hsize_t, hsize_t> shape(hid_t parent, const std::string& name)
{
    Handle set(check(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), "open dataset " + name), H5Dclose);
    Handle space(H5Dget_space(set), H5Sclose);
    hsize_t dims[2] = {0, 1};
    const int rank = H5Sget_simple_extent_ndims(space);
    if (rank < 1 || rank > 2) throw std::runtime_error("HDF5: dataset " + name + " has rank " + std::to_string(rank));
    H5Sget_simple_extent_dims(space, dims, nullptr);
    return {dims[0], rank == 1 ? 1 : dims[1]};
}

template <class T> std::vector<T> read(hid_t parent, const std::string& name, hsize_t expectCols = 1)
{
    const auto [rows, cols] = shape(parent, name);
    if (cols != expectCols)
        throw std::runtime_error("HDF5: dataset " + name + " has " + std::to_string(cols) + " columns, expected " +
                                 std::to_string(expectCols));
    std::vector<T> out(rows * cols);
    Handle set(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose);
    if (!out.empty()) check(H5Dread(set, nativeType<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), "read " + name);
    return out;
}
inline std::vector<Vec3> readVec3(hid_t parent, const std::string& name)
{
    const auto flat = read<double>(parent, name, 3);
    std::vector<Vec3> out(flat.size() / 3);
    for (std::size_t k = 0; k < out.size(); ++k) out[k] = {flat[3 * k], flat[3 * k + 1], flat[3 * k + 2]};
    return out;
}

inline void attribute(hid_t obj, const std::string& name, const std::string& value)
{
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type, std::max<std::size_t>(value.size(), 1));
    H5Tset_strpad(type, H5T_STR_NULLPAD);
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle attr(check(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), "create attribute " + name),
                H5Aclose);
    check(H5Awrite(attr, type, value.c_str()), "write attribute " + name);
}
template <class T> void attribute(hid_t obj, const std::string& name, T value)
{
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle attr(check(H5Acreate2(obj, name.c_str(), nativeType<T>(), space, H5P_DEFAULT, H5P_DEFAULT),
                      "create attribute " + name),
                H5Aclose);
    check(H5Awrite(attr, nativeType<T>(), &value), "write attribute " + name);
}
inline void attribute(hid_t obj, const std::string& name, const Vec3& v)
{
    const hsize_t dims[1] = {3};
    Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose);
    Handle attr(check(H5Acreate2(obj, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT),
                      "create attribute " + name),
                H5Aclose);
    check(H5Awrite(attr, H5T_NATIVE_DOUBLE, &v), "write attribute " + name);
}

template <class T> T readAttribute(hid_t obj, const std::string& name)
{
    Handle attr(check(H5Aopen(obj, name.c_str(), H5P_DEFAULT), "open attribute " + name), H5Aclose);
    T value{};
    check(H5Aread(attr, nativeType<T>(), &value), "read attribute " + name);
    return value;
}
inline Vec3 readVec3Attribute(hid_t obj, const std::string& name)
{
    Handle attr(check(H5Aopen(obj, name.c_str(), H5P_DEFAULT), "open attribute " + name), H5Aclose);
    Vec3 v;
    check(H5Aread(attr, H5T_NATIVE_DOUBLE, &v), "read attribute " + name);
    return v;
}
/// A text as a scalar string dataset: unlike an attribute (64 kB at most in a compact header)
/// it has no size limit.
inline void writeText(hid_t parent, const std::string& name, const std::string& value)
{
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type, std::max<std::size_t>(value.size(), 1));
    H5Tset_strpad(type, H5T_STR_NULLPAD);
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle set(check(H5Dcreate2(parent, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                     "create dataset " + name),
               H5Dclose);
    check(H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, value.c_str()), "write dataset " + name);
}
inline std::string readText(hid_t parent, const std::string& name)
{
    Handle set(check(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), "open dataset " + name), H5Dclose);
    Handle type(H5Dget_type(set), H5Tclose);
    std::string s(H5Tget_size(type), '\0');
    check(H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, s.data()), "read dataset " + name);
    while (!s.empty() && s.back() == '\0') s.pop_back();
    return s;
}

inline std::string readStringAttribute(hid_t obj, const std::string& name)
{
    Handle attr(check(H5Aopen(obj, name.c_str(), H5P_DEFAULT), "open attribute " + name), H5Aclose);
    Handle type(H5Aget_type(attr), H5Tclose);
    std::string s(H5Tget_size(type), '\0');
    check(H5Aread(attr, type, s.data()), "read attribute " + name);
    while (!s.empty() && s.back() == '\0') s.pop_back();
    return s;
}

} // namespace pellet::h5
