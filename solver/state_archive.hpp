// A run's state as named fields in a fixed order: the body of a checkpoint
// (run_checkpoint.hpp). Each piece of state names its members once, in a function
//   template <class Archive> void describe(Archive& a, T& x) { a("x", x.x); ... }
// (or a member `describe(Archive&)`), placed beside the type's definition; the same function
// writes (StateWriter) and reads (StateReader), so the two directions cannot drift apart.
// Only what a bit-identical continuation needs is described: parameters come from the job's
// inputs, caches and scratch are rebuilt.
//
// Encoding, per field: the name (u16 length, bytes), a tag (u8 kind, u8 element size), the
// value: scalars raw; strings, vectors of numbers u64 count then the raw elements; lists of
// structures u64 count then each element's fields. Native byte order and sizes (the
// checkpoint file records the platform). A reader that meets another name or tag, or a
// count that runs past the end, throws CheckpointError: a state is read whole or refused.
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <deque>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

namespace porodem {

class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace archive_detail {

enum class Kind : std::uint8_t { scalar = 1, text = 2, numbers = 3, list = 4, optional = 5, fields = 6 };

template <class T> struct is_list : std::false_type {};
template <class T> struct is_list<std::vector<T>> : std::true_type { using element = T; };
template <class T> struct is_list<std::deque<T>> : std::true_type { using element = T; };
template <class T> struct is_optional : std::false_type {};
template <class T> struct is_optional<std::optional<T>> : std::true_type {};
template <class T> struct is_array : std::false_type {};
template <class T, std::size_t N> struct is_array<std::array<T, N>> : std::true_type {};

template <class T>
constexpr bool is_number = std::is_arithmetic_v<T> || std::is_enum_v<T>;

// A type describes itself by a member describe(a) or by a free describe(a, x) found by ADL.
template <class A, class T>
concept has_member_describe = requires(A& a, T& x) { x.describe(a); };

template <class A, class T>
void describe_fields(A& a, T& x) {
  if constexpr (has_member_describe<A, T>) x.describe(a);
  else describe(a, x);
}

}  // namespace archive_detail

class StateWriter {
 public:
  static constexpr bool reading = false;

  template <class T>
  void operator()(std::string_view name, const T& value) {
    put_name(name);
    put(value);
  }

  const std::string& bytes() const { return out_; }
  std::string take() { return std::move(out_); }

 private:
  using Kind = archive_detail::Kind;

  void raw(const void* p, std::size_t n) { out_.append(static_cast<const char*>(p), n); }
  template <class T> void scalar(T v) { raw(&v, sizeof v); }
  void tag(Kind k, std::size_t element_size) {
    scalar(static_cast<std::uint8_t>(k));
    scalar(static_cast<std::uint8_t>(element_size));
  }
  void put_name(std::string_view name) {
    scalar(static_cast<std::uint16_t>(name.size()));
    raw(name.data(), name.size());
  }

  template <class T>
  void put(const T& v) {
    using namespace archive_detail;
    if constexpr (is_number<T>) {
      tag(Kind::scalar, sizeof(T));
      scalar(v);
    } else if constexpr (std::is_same_v<T, std::string>) {
      tag(Kind::text, 1);
      scalar(static_cast<std::uint64_t>(v.size()));
      raw(v.data(), v.size());
    } else if constexpr (std::is_same_v<T, nlohmann::json>) {
      put(v.dump());
    } else if constexpr (is_array<T>::value) {
      static_assert(is_number<typename T::value_type>, "arrays of numbers only");
      tag(Kind::numbers, sizeof(typename T::value_type));
      scalar(static_cast<std::uint64_t>(v.size()));
      raw(v.data(), sizeof(typename T::value_type) * v.size());
    } else if constexpr (is_list<T>::value) {
      using E = typename is_list<T>::element;
      if constexpr (is_number<E> && std::is_same_v<T, std::vector<E>>) {
        tag(Kind::numbers, sizeof(E));
        scalar(static_cast<std::uint64_t>(v.size()));
        raw(v.data(), sizeof(E) * v.size());
      } else {
        tag(Kind::list, 0);
        scalar(static_cast<std::uint64_t>(v.size()));
        for (const auto& e : v) put(e);
      }
    } else if constexpr (is_optional<T>::value) {
      tag(Kind::optional, 0);
      scalar(static_cast<std::uint8_t>(v.has_value()));
      if (v) put(*v);
    } else {
      tag(Kind::fields, 0);
      // describe() takes a mutable reference so that one function serves both directions;
      // a writer only reads through it.
      archive_detail::describe_fields(*this, const_cast<T&>(v));
    }
  }

  std::string out_;
};

class StateReader {
 public:
  static constexpr bool reading = true;

  explicit StateReader(std::string_view bytes) : in_(bytes) {}

  template <class T>
  void operator()(std::string_view name, T& value) {
    expect_name(name);
    get(value, name);
  }

  bool at_end() const { return pos_ == in_.size(); }
  // Refuses a state with anything left over after the last field.
  void finish() const {
    if (!at_end()) throw CheckpointError("checkpoint: " + std::to_string(in_.size() - pos_) + " bytes after the last field");
  }

 private:
  using Kind = archive_detail::Kind;

  void raw(void* p, std::size_t n) {
    if (n > in_.size() - pos_) throw CheckpointError("checkpoint: the state ends early (truncated)");
    std::memcpy(p, in_.data() + pos_, n);
    pos_ += n;
  }
  template <class T> T scalar() {
    T v;
    raw(&v, sizeof v);
    return v;
  }
  void expect_tag(Kind k, std::size_t element_size, std::string_view name) {
    const auto kind = scalar<std::uint8_t>();
    const auto size = scalar<std::uint8_t>();
    if (kind != static_cast<std::uint8_t>(k) || size != static_cast<std::uint8_t>(element_size))
      throw CheckpointError("checkpoint: field \"" + std::string(name) + "\" has another type");
  }
  void expect_name(std::string_view name) {
    const auto n = scalar<std::uint16_t>();
    if (n > in_.size() - pos_) throw CheckpointError("checkpoint: the state ends early (truncated)");
    const std::string_view found = in_.substr(pos_, n);
    pos_ += n;
    if (found != name)
      throw CheckpointError("checkpoint: field \"" + std::string(found) + "\" where \"" + std::string(name) +
                            "\" was expected (another state layout)");
  }
  // A count of elements of `element_size` bytes that must fit in what is left.
  std::size_t count(std::size_t element_size) {
    const auto n = scalar<std::uint64_t>();
    if (element_size > 0 && n > (in_.size() - pos_) / element_size)
      throw CheckpointError("checkpoint: a count runs past the end of the state (truncated or corrupt)");
    if (element_size == 0 && n > in_.size() - pos_)
      throw CheckpointError("checkpoint: a count runs past the end of the state (truncated or corrupt)");
    return static_cast<std::size_t>(n);
  }

  template <class T>
  void get(T& v, std::string_view name) {
    using namespace archive_detail;
    if constexpr (is_number<T>) {
      expect_tag(Kind::scalar, sizeof(T), name);
      raw(&v, sizeof(T));
    } else if constexpr (std::is_same_v<T, std::string>) {
      expect_tag(Kind::text, 1, name);
      v.resize(count(1));
      raw(v.data(), v.size());
    } else if constexpr (std::is_same_v<T, nlohmann::json>) {
      std::string text;
      get(text, name);
      try {
        v = nlohmann::json::parse(text);
      } catch (const nlohmann::json::exception&) {
        throw CheckpointError("checkpoint: field \"" + std::string(name) + "\" is not JSON");
      }
    } else if constexpr (is_array<T>::value) {
      using E = typename T::value_type;
      expect_tag(Kind::numbers, sizeof(E), name);
      if (count(sizeof(E)) != v.size())
        throw CheckpointError("checkpoint: field \"" + std::string(name) + "\" has another length");
      raw(v.data(), sizeof(E) * v.size());
    } else if constexpr (is_list<T>::value) {
      using E = typename is_list<T>::element;
      if constexpr (is_number<E> && std::is_same_v<T, std::vector<E>>) {
        expect_tag(Kind::numbers, sizeof(E), name);
        v.resize(count(sizeof(E)));
        raw(v.data(), sizeof(E) * v.size());
      } else {
        expect_tag(Kind::list, 0, name);
        const std::size_t n = count(0);
        v.clear();
        v.resize(n);
        for (auto& e : v) get(e, name);
      }
    } else if constexpr (is_optional<T>::value) {
      expect_tag(Kind::optional, 0, name);
      if (scalar<std::uint8_t>()) {
        v.emplace();
        get(*v, name);
      } else {
        v.reset();
      }
    } else {
      expect_tag(Kind::fields, 0, name);
      archive_detail::describe_fields(*this, v);
    }
  }

  std::string_view in_;
  std::size_t pos_ = 0;
};

}  // namespace porodem
