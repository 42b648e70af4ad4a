#include "io/hdf5.h"

#include <H5Cpp.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <utility>

#include "core/error.h"
#include "core/node.h"
#include "io/atomic_file.h"
#include "io/json.h"

namespace exo::io {

namespace {

/* how the in-memory file grows */
constexpr std::size_t kCoreIncrement = std::size_t{4} << 20;

/* silence the C library's error-stack printing once; we report through exceptions */
void quiet_hdf5() {
  static const bool once = [] {
    H5::Exception::dontPrint();
    return true;
  }();
  (void)once;
}

H5::StrType utf8_type() {
  H5::StrType st(H5::PredType::C_S1, H5T_VARIABLE);
  st.setCset(H5T_CSET_UTF8);
  return st;
}

std::string parent_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos || slash == 0) return "/";
  return path.substr(0, slash);
}

}  // namespace

/* The file is built in memory (HDF5's core driver, no backing store) and written to disk by the writer itself at
   commit, into the temp file it created at construction. HDF5 never sees a disk error: its 1.10 library cannot
   close a file whose flush failed (the metadata cache stays in a half-flushed state, "slist already enabled"), and
   the failed close frees the file but leaves it registered, so the next close (the C++ object's destructor, or the
   library's shutdown at exit) was SIGSEGV in H5F__close. A full disk is now one failed write() of the image. */
struct H5Writer::Impl {
  TempFile temp;
  int fd = -1;  ///< the temp file on disk, created first, written at commit.
  std::unique_ptr<H5::H5File> file;
  Provenance provenance;
  bool has_provenance = false;
  explicit Impl(const std::string& final_path) : temp(final_path) {}
  ~Impl() {
    if (fd >= 0) ::close(fd);
  }

  /* A file that will not be published: its one close (in memory). A close that still failed (an HDF5-internal
     error) leaves the object to the library rather than closing it twice. Idempotent. */
  void abandon() noexcept {
    if (!file) return;
    try {
      file->close();
      file.reset();
    } catch (...) {
      (void)file.release();
    }
  }

  bool exists(const std::string& p) {
    if (p == "/") return true;
    /* check each prefix: H5Lexists fails on missing intermediate groups */
    std::size_t pos = 1;
    while (true) {
      const std::size_t next = p.find('/', pos);
      const std::string prefix = p.substr(0, next);
      if (H5Lexists(file->getId(), prefix.c_str(), H5P_DEFAULT) <= 0) return false;
      if (next == std::string::npos) return true;
      pos = next + 1;
    }
  }

  void ensure_group(const std::string& g) {
    if (g.empty() || g == "/" || exists(g)) return;
    ensure_group(parent_of(g));
    file->createGroup(g);
  }

  H5::H5Object* open_object(const std::string& object, std::optional<H5::Group>& g,
                            std::optional<H5::DataSet>& d) {
    if (object == "/" || object.empty()) {
      g = file->openGroup("/");
      return &*g;
    }
    if (!exists(object)) ensure_group(object);
    if (file->childObjType(object) == H5O_TYPE_DATASET) {
      d = file->openDataSet(object);
      return &*d;
    }
    g = file->openGroup(object);
    return &*g;
  }
};

H5Writer::H5Writer(const std::string& path) : path_(path), impl_(std::make_unique<Impl>(path)) {
  quiet_hdf5();
  /* the temp file first (a new file, O_EXCL|O_NOFOLLOW: a link planted at its name is not followed), so that a
     folder that cannot take it fails before any work */
  impl_->fd = ::open(impl_->temp.temp().c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (impl_->fd < 0) throw_write_error(path, "cannot create HDF5 file " + impl_->temp.temp(), errno);
  try {
    H5::FileAccPropList access;
    access.setCore(kCoreIncrement, false);  // in memory only: commit() writes the image
    impl_->file = std::make_unique<H5::H5File>(impl_->temp.temp(), H5F_ACC_TRUNC, H5::FileCreatPropList::DEFAULT,
                                               access);
  } catch (const H5::Exception& e) {
    throw std::runtime_error(path + ": cannot create the HDF5 file in memory (" + e.getDetailMsg() + ")");
  }
}

H5Writer::~H5Writer() {
  if (impl_) impl_->abandon();  // never committed: nothing of it is published (the temp file goes with `temp`)
}

void H5Writer::set_provenance(const Provenance& p) {
  impl_->provenance = p;
  impl_->has_provenance = true;
}

void H5Writer::create_group(const std::string& group) {
  try {
    impl_->ensure_group(group);
  } catch (const H5::Exception& e) {
    throw_write_error(path_, "cannot create group " + group + " (" + e.getDetailMsg() + ")", errno);
  }
}

static void write_dataset(H5Writer::Impl& impl, const std::string& file_path, const std::string& path,
                          int rank, const hsize_t* dims, const H5::PredType& mem_type, const void* data,
                          std::string_view units, const std::vector<std::string>& columns) {
  try {
    impl.ensure_group(parent_of(path));
    H5::DSetCreatPropList props;
    hsize_t chunk[2] = {std::max<hsize_t>(1, std::min<hsize_t>(dims[0], 4096)), rank == 2 ? std::max<hsize_t>(1, dims[1]) : 1};
    if (rank == 2 && chunk[0] * chunk[1] > 262144) chunk[0] = std::max<hsize_t>(1, 262144 / chunk[1]);
    props.setChunk(rank, chunk);
    props.setShuffle();
    props.setDeflate(4);
    H5::DataSpace space(rank, dims);
    H5::DataSet ds = impl.file->createDataSet(path, mem_type, space, props);
    if (dims[0] > 0 && (rank == 1 || dims[1] > 0)) ds.write(data, mem_type);
    const H5::StrType st = utf8_type();
    ds.createAttribute("units", st, H5::DataSpace(H5S_SCALAR)).write(st, std::string(units));
    if (!columns.empty()) {
      std::vector<const char*> ptrs;
      for (const auto& c : columns) ptrs.push_back(c.c_str());
      const hsize_t n = ptrs.size();
      ds.createAttribute("columns", st, H5::DataSpace(1, &n)).write(st, ptrs.data());
    }
  } catch (const H5::Exception& e) {
    throw_write_error(file_path, "cannot write dataset " + path + " (" + e.getDetailMsg() + ")", errno);
  }
}

void H5Writer::write_matrix(const std::string& path, std::size_t rows, std::size_t cols, const double* data,
                            std::string_view units, const std::vector<std::string>& columns) {
  if (!columns.empty() && columns.size() != cols) {
    throw InputError(path_, path + ": " + std::to_string(columns.size()) + " column names for " +
                                std::to_string(cols) + " columns");
  }
  const hsize_t dims[2] = {rows, cols};
  write_dataset(*impl_, path_, path, 2, dims, H5::PredType::NATIVE_DOUBLE, data, units, columns);
}

void H5Writer::write_vector(const std::string& path, const std::vector<double>& values, std::string_view units) {
  const hsize_t dims[1] = {values.size()};
  write_dataset(*impl_, path_, path, 1, dims, H5::PredType::NATIVE_DOUBLE, values.data(), units, {});
}

void H5Writer::write_bytes(const std::string& path, std::string_view bytes, std::string_view mime_type) {
  const hsize_t dims[1] = {bytes.size()};
  write_dataset(*impl_, path_, path, 1, dims, H5::PredType::NATIVE_UINT8, bytes.data(), "1", {});
  set_attribute(path, "mime_type", mime_type);
}

void H5Writer::set_attribute(const std::string& object, const std::string& name, std::string_view value) {
  std::optional<H5::Group> g;
  std::optional<H5::DataSet> d;
  try {
    H5::H5Object* obj = impl_->open_object(object, g, d);
    if (obj->attrExists(name)) obj->removeAttr(name);
    const H5::StrType st = utf8_type();
    obj->createAttribute(name, st, H5::DataSpace(H5S_SCALAR)).write(st, std::string(value));
  } catch (const H5::Exception& e) {
    throw_write_error(path_, "cannot write attribute " + object + "@" + name + " (" + e.getDetailMsg() + ")", errno);
  }
}

template <typename T>
static void set_numeric_attribute(H5Writer::Impl& impl, const std::string& file_path, const std::string& object,
                                  const std::string& name, const H5::PredType& type, T value) {
  std::optional<H5::Group> g;
  std::optional<H5::DataSet> d;
  try {
    H5::H5Object* obj = impl.open_object(object, g, d);
    if (obj->attrExists(name)) obj->removeAttr(name);
    obj->createAttribute(name, type, H5::DataSpace(H5S_SCALAR)).write(type, &value);
  } catch (const H5::Exception& e) {
    throw_write_error(file_path, "cannot write attribute " + object + "@" + name + " (" + e.getDetailMsg() + ")", errno);
  }
}

void H5Writer::set_attribute(const std::string& object, const std::string& name, double value) {
  set_numeric_attribute(*impl_, path_, object, name, H5::PredType::NATIVE_DOUBLE, value);
}

void H5Writer::set_attribute(const std::string& object, const std::string& name, std::int64_t value) {
  set_numeric_attribute(*impl_, path_, object, name, H5::PredType::NATIVE_INT64, value);
}

void H5Writer::commit() {
  if (impl_->has_provenance) {
    Provenance& p = impl_->provenance;
    if (p.end_time.empty()) p.end_time = utc_now_iso8601();
    Node inputs = Node::make_map({}, "");
    for (const auto& [path, hash] : p.input_hashes) inputs.set(path, string_node(hash));
    set_attribute("/", "stage", p.stage);
    set_attribute("/", "config_hash", p.config_hash);
    set_attribute("/", "input_hashes", to_json(inputs));
    set_attribute("/", "seed", std::to_string(p.seed));
    set_attribute("/", "git_revision", p.git_revision);
    set_attribute("/", "executable_hash", p.executable_hash);
    set_attribute("/", "program_version", p.program_version);
    set_attribute("/", "start_time", p.start_time);
    set_attribute("/", "end_time", p.end_time);
    set_attribute("/", "config_yaml", p.config_yaml);
  }
  /* the finished image, out of memory; then the in-memory file is closed (nothing of it touches the disk) */
  std::string image;
  try {
    impl_->file->flush(H5F_SCOPE_GLOBAL);
    const ssize_t size = H5Fget_file_image(impl_->file->getId(), nullptr, 0);
    if (size < 0) throw H5::FileIException("H5Fget_file_image", "cannot size the file image");
    image.resize(static_cast<std::size_t>(size));
    if (H5Fget_file_image(impl_->file->getId(), image.data(), image.size()) != size)
      throw H5::FileIException("H5Fget_file_image", "cannot copy the file image");
    impl_->file->close();
    impl_->file.reset();
  } catch (const H5::Exception& e) {
    throw std::runtime_error(path_ + ": cannot finish the HDF5 file in memory (" + e.getDetailMsg() + ")");
  }
  /* the one write to disk: a full disk fails here, and the temp file goes with the writer */
  for (std::size_t done = 0; done < image.size();) {
    const ssize_t n = ::write(impl_->fd, image.data() + done, image.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw_write_error(path_, "cannot write the HDF5 file", errno);
    done += static_cast<std::size_t>(n);
  }
  const int fd = std::exchange(impl_->fd, -1);
  if (::close(fd) != 0) throw_write_error(path_, "cannot close the HDF5 file", errno);
  impl_->temp.commit();
}

struct H5Reader::Impl {
  H5::H5File file;
  bool exists(const std::string& p) const {
    if (p == "/" || p.empty()) return true;
    std::size_t pos = 1;
    while (true) {
      const std::size_t next = p.find('/', pos);
      const std::string prefix = p.substr(0, next);
      if (H5Lexists(file.getId(), prefix.c_str(), H5P_DEFAULT) <= 0) return false;
      if (next == std::string::npos) return true;
      pos = next + 1;
    }
  }
  bool is_dataset(const std::string& p) const {
    try {
      return file.childObjType(p) == H5O_TYPE_DATASET;
    } catch (const H5::Exception&) {
      return false;
    }
  }
};

H5Reader::H5Reader(const std::string& path) : path_(path) {
  quiet_hdf5();
  if (!file_exists(path)) throw InputError(path, "no such file");
  try {
    impl_ = std::make_unique<Impl>(Impl{H5::H5File(path, H5F_ACC_RDONLY)});
  } catch (const H5::Exception& e) {
    throw InputError(path, "not a readable HDF5 file (" + e.getDetailMsg() + ")");
  }
}

H5Reader::~H5Reader() = default;

bool H5Reader::exists(const std::string& object) const { return impl_->exists(object); }

Matrix H5Reader::read_matrix(const std::string& path) const {
  if (!impl_->exists(path) || !impl_->is_dataset(path)) throw InputError(path_, "no dataset " + path);
  try {
    H5::DataSet ds = impl_->file.openDataSet(path);
    H5::DataSpace space = ds.getSpace();
    const int rank = space.getSimpleExtentNdims();
    if (rank < 1 || rank > 2) throw InputError(path_, path + ": expected a 1-D or 2-D dataset");
    hsize_t dims[2] = {0, 1};
    space.getSimpleExtentDims(dims);
    Matrix m;
    m.rows = dims[0];
    m.cols = rank == 2 ? dims[1] : 1;
    m.data.resize(m.rows * m.cols);
    if (!m.data.empty()) ds.read(m.data.data(), H5::PredType::NATIVE_DOUBLE);
    return m;
  } catch (const H5::Exception& e) {
    throw InputError(path_, "cannot read dataset " + path + " (" + e.getDetailMsg() + ")");
  }
}

std::string H5Reader::read_bytes(const std::string& path) const {
  if (!impl_->exists(path) || !impl_->is_dataset(path)) throw InputError(path_, "no dataset " + path);
  try {
    H5::DataSet ds = impl_->file.openDataSet(path);
    hsize_t n = 0;
    ds.getSpace().getSimpleExtentDims(&n);
    std::string bytes(n, '\0');
    if (n) ds.read(bytes.data(), H5::PredType::NATIVE_UINT8);
    return bytes;
  } catch (const H5::Exception& e) {
    throw InputError(path_, "cannot read dataset " + path + " (" + e.getDetailMsg() + ")");
  }
}

template <typename F>
static auto with_attribute(const H5Reader::Impl& impl, const std::string& file, const std::string& object,
                           const std::string& name, F&& f) {
  if (!impl.exists(object)) throw InputError(file, "no object " + object);
  try {
    H5::Attribute a;
    if (object == "/" || object.empty()) {
      H5::Group g = impl.file.openGroup("/");
      if (!g.attrExists(name)) throw InputError(file, "no attribute " + object + "@" + name);
      a = g.openAttribute(name);
    } else if (impl.is_dataset(object)) {
      H5::DataSet d = impl.file.openDataSet(object);
      if (!d.attrExists(name)) throw InputError(file, "no attribute " + object + "@" + name);
      a = d.openAttribute(name);
    } else {
      H5::Group g = impl.file.openGroup(object);
      if (!g.attrExists(name)) throw InputError(file, "no attribute " + object + "@" + name);
      a = g.openAttribute(name);
    }
    return f(a);
  } catch (const H5::Exception& e) {
    throw InputError(file, "cannot read attribute " + object + "@" + name + " (" + e.getDetailMsg() + ")");
  }
}

std::string H5Reader::read_string_attribute(const std::string& object, const std::string& name) const {
  return with_attribute(*impl_, path_, object, name, [&](H5::Attribute& a) {
    if (a.getTypeClass() != H5T_STRING) throw InputError(path_, object + "@" + name + ": not a string");
    std::string s;
    a.read(a.getStrType(), s);
    return s;
  });
}

double H5Reader::read_double_attribute(const std::string& object, const std::string& name) const {
  return with_attribute(*impl_, path_, object, name, [&](H5::Attribute& a) {
    if (a.getTypeClass() != H5T_FLOAT && a.getTypeClass() != H5T_INTEGER) {
      throw InputError(path_, object + "@" + name + ": not a number");
    }
    double v = 0;
    a.read(H5::PredType::NATIVE_DOUBLE, &v);
    return v;
  });
}

std::int64_t H5Reader::read_int_attribute(const std::string& object, const std::string& name) const {
  return with_attribute(*impl_, path_, object, name, [&](H5::Attribute& a) {
    if (a.getTypeClass() != H5T_INTEGER) throw InputError(path_, object + "@" + name + ": not an integer");
    std::int64_t v = 0;
    a.read(H5::PredType::NATIVE_INT64, &v);
    return v;
  });
}

bool H5Reader::has_attribute(const std::string& object, const std::string& name) const {
  if (!impl_->exists(object)) return false;
  return H5Aexists_by_name(impl_->file.getId(), object.empty() ? "/" : object.c_str(), name.c_str(),
                           H5P_DEFAULT) > 0;
}

std::vector<std::string> H5Reader::list(const std::string& group) const {
  if (!impl_->exists(group)) throw InputError(path_, "no group " + group);
  std::vector<std::string> names;
  try {
    H5::Group g = impl_->file.openGroup(group.empty() ? "/" : group);
    const hsize_t n = g.getNumObjs();
    for (hsize_t i = 0; i < n; ++i) names.push_back(g.getObjnameByIdx(i));
  } catch (const H5::Exception& e) {
    throw InputError(path_, "cannot list group " + group + " (" + e.getDetailMsg() + ")");
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<std::string> H5Reader::read_columns(const std::string& path) const {
  if (!has_attribute(path, "columns")) return {};
  return with_attribute(*impl_, path_, path, "columns", [&](H5::Attribute& a) {
    hsize_t n = 0;
    a.getSpace().getSimpleExtentDims(&n);
    std::vector<char*> ptrs(n, nullptr);
    a.read(a.getStrType(), ptrs.data());
    std::vector<std::string> cols;
    for (char* p : ptrs) {
      cols.emplace_back(p ? p : "");
      std::free(p);
    }
    return cols;
  });
}

}  // namespace exo::io
