// voxel.ingest(DEM, out=DIR, **options): the options of `voxel ingest` (app/ingest_flags.hpp), by
// the flag's name with _ for - (z_unit= for --z-unit), parsed by the CLI's own flag table so that
// their checks and errors are the CLI's. Values: True for a flag (False: not given), a list for an
// option given several values (imagery, bands), a dict for --config KEY VALUE, else the value's str().
#include <pybind11/stl.h>

#include <algorithm>
#include <cctype>

#include "bindings.hpp"
#include "ingest_flags.hpp"
#include "voxel/ingest/ingest.hpp"

namespace voxel::python {

namespace {

std::string flag_of(std::string keyword) {
  std::replace(keyword.begin(), keyword.end(), '_', '-');
  return "--" + keyword;
}

std::string token(py::handle v) { return py::str(v).cast<std::string>(); }  // os.PathLike: its path

// "--z-unit: ..." -> "z_unit: ..." for every option of `app` (CLI11 names the flag).
std::string keyword_message(std::string message, const CLI::App& app) {
  for (const CLI::Option* opt : app.get_options())
    for (std::string keyword : opt->get_lnames()) {
      const std::string flag = "--" + keyword;
      std::replace(keyword.begin(), keyword.end(), '-', '_');
      for (std::size_t at = message.find(flag); at != std::string::npos; at = message.find(flag, at + 1)) {
        const std::size_t end = at + flag.size();
        if (end == message.size() || (!std::isalnum(static_cast<unsigned char>(message[end])) && message[end] != '-'))
          message.replace(at, flag.size(), keyword);
      }
    }
  return message;
}

py::object ingest(const py::object& dem, const py::kwargs& kwargs) {
  CLI::App app{"voxel.ingest"};
  IngestFlags flags;
  flags.add_to(app);
  std::vector<std::string> args;  // as on the command line; the DEM after "--"
  for (const auto& [key, value] : kwargs) {
    const std::string name = key.cast<std::string>(), flag = flag_of(name);
    const CLI::Option* opt = app.get_option_no_throw(flag);
    if (!opt || opt->get_positional() || name == "help" || name.find('-') != std::string::npos)
      throw py::type_error("ingest() got an unexpected keyword argument '" + name + "'");
    if (value.is_none()) continue;                      // None: not given (the default)
    const bool is_flag = opt->get_expected_max() == 0;  // add_flag: no value
    if (is_flag != py::isinstance<py::bool_>(value))
      throw py::value_error(name + ": " + py::repr(value).cast<std::string>() +
                            (is_flag ? " is not True or False" : " is not a value (True/False are for flags)"));
    if (is_flag && !value.cast<bool>()) continue;
    args.push_back(flag);
    if (is_flag) continue;
    if (py::isinstance<py::dict>(value)) {  // config={"KEY": "VALUE"}: --config KEY VALUE each
      args.pop_back();
      for (const auto& [k, v] : value.cast<py::dict>()) args.insert(args.end(), {flag, token(k), token(v)});
    } else if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
      for (py::handle v : value) args.push_back(token(v));
    } else {
      args.push_back(token(value));
    }
  }
  args.insert(args.end(), {"--", token(dem)});
  std::reverse(args.begin(), args.end());  // CLI11 takes the arguments last first
  IngestOptions options;
  try {
    app.parse(args);
    options = flags.options(app);
  } catch (const CLI::ParseError& e) {
    throw py::value_error(keyword_message(e.what(), app));
  } catch (const Error& e) {
    throw value_error(e);
  }
  IngestResult result;
  try {
    py::gil_scoped_release release;
    result = voxel::ingest(options);
  } catch (const Error& e) {
    // As the CLI's exit codes: an error about an input file, the output or an option is the
    // caller's (ValueError), any other a failure of the run.
    bool input = e.subject() == options.dem || e.subject() == options.out || e.subject().rfind("--", 0) == 0;
    for (const auto& i : options.imagery) input = input || e.subject() == i;
    if (input) throw value_error(e);
    throw std::runtime_error(e.what());
  }
  py::object summary = py::module_::import("json").attr("loads")(result.summary().dump());
  if (!result.warnings.empty()) {
    py::object warn = py::module_::import("warnings").attr("warn");
    for (const std::string& w : result.warnings) warn("voxel.ingest: " + w);
  }
  return summary;
}

}  // namespace

void bind_ingest(py::module_& m) {
  m.def("ingest", &ingest, py::arg("dem"),
        "ingest(dem, out=DIR, **options) -> dict: `voxel ingest DEM --out DIR` with the CLI's options as keywords "
        "(--z-unit FT: z_unit='ft', --force: force=True, --imagery A B: imagery=['A', 'B'], --config K V: "
        "config={'K': 'V'}). Returns the summary `voxel ingest --json` prints. An unknown option raises TypeError, "
        "a bad value ValueError naming it.");
}

}  // namespace voxel::python
