// The compiled contract as JSON, for `float-sim --print-protocol` and the cross-language check:
// {"protocol_version":1,"commands":[{"name","number","ack","params":[{"name","kind","min","max",
// "unit","choices"}],"slots":[...],"effect","group","confirm","reply","runs","job","motion",
// "precondition"}],"idle":[...],"stop_data":"STOP_DATA","data_total":"DATA_TOTAL",
// "status_states":{...},...,"mate":{...},"phases":{...},"legacy_phases":{...},"spec_columns":[...],
// "flash_columns":[...]}
#pragma once

#include <ostream>
#include <string>

namespace fs::protocol {

void writeProtocolJson(std::ostream& out);
std::string protocolJson();

}  // namespace fs::protocol
