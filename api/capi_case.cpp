// The C API's cases and campaigns (icetraj.h): thin wrappers over api::Case, api::run, api::Result.
#include "capi_args.hpp"
#include "capi_errors.hpp"

using icetraj::capi::guarded;
using icetraj::capi::outHandle;
using icetraj::capi::text;
using icetraj::capi::use;

extern "C" {

icetraj_status icetraj_case_load(const char* path, icetraj_case** out) {
  return guarded(__func__, [&] {
    outHandle(out);
    *out = new icetraj_case{icetraj::api::Case::load(text(path, "path")), {}};
  });
}

icetraj_status icetraj_case_from_yaml(const char* yaml, const char* base_dir, icetraj_case** out) {
  return guarded(__func__, [&] {
    outHandle(out);
    *out = new icetraj_case{icetraj::api::Case::fromYaml(text(yaml, "yaml"), base_dir ? base_dir : ""), {}};
  });
}

icetraj_status icetraj_case_set(icetraj_case* c, const char* key, const char* value) {
  return guarded(__func__, [&] { use(c, "c").c.set(text(key, "key"), text(value, "value")); });
}

icetraj_status icetraj_case_json(const icetraj_case* c, const char** json) {
  return guarded(__func__, [&] {
    if (!json) throw icetraj::InputError("json is NULL");
    auto& h = const_cast<icetraj_case&>(use(c, "c"));  // (the text is the handle's to keep)
    h.json = h.c.json();
    *json = h.json.c_str();
  });
}

void icetraj_case_free(icetraj_case* c) { delete c; }

icetraj_status icetraj_run(const icetraj_case* c, const char* out_dir, int threads, icetraj_result** out) {
  return guarded(__func__, [&] {
    outHandle(out);
    icetraj::api::RunOptions opt;
    if (out_dir) opt.out_dir = out_dir;
    opt.threads = threads;
    *out = new icetraj_result{icetraj::api::run(use(c, "c").c, opt)};
  });
}

icetraj_status icetraj_result_size(const icetraj_result* r, int64_t* samples, int* columns) {
  return guarded(__func__, [&] {
    const icetraj::api::Result& res = use(r, "r").r;
    if (samples) *samples = res.sampleCount();
    if (columns) *columns = int(res.columnNames().size());
  });
}

icetraj_status icetraj_result_column_name(const icetraj_result* r, int column, const char** name) {
  return guarded(__func__, [&] {
    const auto& names = use(r, "r").r.columnNames();
    if (!name) throw icetraj::InputError("name is NULL");
    if (column < 0 || std::size_t(column) >= names.size())
      throw icetraj::InputError("column " + std::to_string(column) + " out of range (0.." +
                                std::to_string(names.size() - 1) + ")");
    *name = names[std::size_t(column)].c_str();
  });
}

icetraj_status icetraj_result_column(const icetraj_result* r, const char* name, double* values, int64_t n) {
  return guarded(__func__, [&] {
    use(r, "r").r.column(text(name, "name"), icetraj::capi::array(values, n, 1, "values"));
  });
}

icetraj_status icetraj_result_reason(const icetraj_result* r, int64_t sample, const char** reason) {
  return guarded(__func__, [&] {
    if (!reason) throw icetraj::InputError("reason is NULL");
    *reason = use(r, "r").r.reason(sample).c_str();
  });
}

icetraj_status icetraj_result_probability(const icetraj_result* r, const char* target, double* p, double* low,
                                          double* high) {
  return guarded(__func__, [&] {
    const icetraj::api::Probability pr = use(r, "r").r.probability(text(target, "target"));
    if (p) *p = pr.p;
    if (low) *low = pr.low;
    if (high) *high = pr.high;
  });
}

icetraj_status icetraj_result_summary_json(const icetraj_result* r, const char** json) {
  return guarded(__func__, [&] {
    if (!json) throw icetraj::InputError("json is NULL");
    *json = use(r, "r").r.summaryJson().c_str();
  });
}

void icetraj_result_free(icetraj_result* r) { delete r; }

}  // extern "C"
