#include "transfer/lesson_guard.h"

#include <cstdlib>
#include <exception>
#include <functional>
#include <memory>
#include <typeinfo>
#include <utility>

#include <cxxabi.h>

#include "core/error.h"

namespace prt {
namespace {

/// The readable name of a type ("std::out_of_range"), the mangled one if demangling fails.
std::string type_name(const std::type_info& t) {
  int status = 0;
  std::unique_ptr<char, decltype(&std::free)> name(
      abi::__cxa_demangle(t.name(), nullptr, nullptr, &status), &std::free);
  return status == 0 && name ? std::string(name.get()) : std::string(t.name());
}

template <typename R, typename... A>
std::function<R(A...)> guarded(std::function<R(A...)> fn, const char* part,
                               const std::string& lesson) {
  if (!fn) return fn;
  return [fn = std::move(fn), part, lesson](A... args) -> R {
    try {
      return fn(std::forward<A>(args)...);
    } catch (const InputError&) {
      throw;
    } catch (const NumericError&) {
      throw;
    } catch (const LessonError&) {
      throw;
    } catch (const std::exception& e) {
      throw LessonError(part, lesson, type_name(typeid(e)), e.what());
    } catch (...) {
      throw LessonError(part, lesson, "", "");
    }
  };
}

}  // namespace

LessonError::LessonError(const std::string& part, const std::string& lesson,
                         const std::string& type, const std::string& what)
    : std::runtime_error(part + " (the " + lesson + " lesson's code) threw " +
                         (type.empty() ? std::string("an exception that is not a std::exception")
                                       : type + (what.empty() ? "" : ": " + what))) {}

Lesson guard_parts(Lesson lesson) {
  const std::string& n = lesson.name;
  lesson.project_light = guarded(std::move(lesson.project_light), "project_light", n);
  lesson.transfer_unshadowed =
      guarded(std::move(lesson.transfer_unshadowed), "transfer_unshadowed", n);
  lesson.transfer_shadowed = guarded(std::move(lesson.transfer_shadowed), "transfer_shadowed", n);
  lesson.transfer_bounce = guarded(std::move(lesson.transfer_bounce), "transfer_bounce", n);
  lesson.rotate_sh_bands12 = guarded(std::move(lesson.rotate_sh_bands12), "rotate_sh_bands12", n);
  lesson.glossy_apply = guarded(std::move(lesson.glossy_apply), "glossy_apply", n);
  lesson.extract_light = guarded(std::move(lesson.extract_light), "extract_light", n);
  lesson.project_light_float32 =
      guarded(std::move(lesson.project_light_float32), "project_light_float32", n);
  lesson.project_light_exact =
      guarded(std::move(lesson.project_light_exact), "project_light_exact", n);
  return lesson;
}

}  // namespace prt
