// What `fathom identify` writes: identified.json (machine-readable, every
// parameter by its SNAME name with value, standard error, 95 % interval,
// initial and prior value, the correlation matrix and the fit per channel) and
// report.md (the same for people, with the plots).
#ifndef FATHOM_SYSID_REPORT_H_
#define FATHOM_SYSID_REPORT_H_

#include <string>
#include <vector>

#include "sysid/identify.h"
#include "sysid/log_data.h"

namespace fathom::sysid {

struct ReportContext {
  std::string log_path, model_path, urdf_out;  // urdf_out: the written model copy
  std::string command;                         // the command line, for the record
  const LogData* log = nullptr;
  IdentifyOptions options;
  std::vector<std::string> plots;              // PNG file names in the output directory
};

void WriteIdentifiedJson(const std::string& path, const IdentifyResult& r, const ReportContext& c);
void WriteReportMarkdown(const std::string& path, const IdentifyResult& r, const ReportContext& c);

}  // namespace fathom::sysid

#endif  // FATHOM_SYSID_REPORT_H_
