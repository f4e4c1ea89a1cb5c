// The command table as JSON, for `float-sim --print-protocol` and the station's cross-check:
// {"protocol_version":1,"commands":[{"name","number","ack","params":[{"name","kind","min","max",
// "unit"}],"effect","group","confirm"}],"idle":[...],"stop_data":"STOP_DATA",
// "data_total":"DATA_TOTAL","status_states":{...},...}
#pragma once

#include <ostream>
#include <string>

namespace fs::protocol {

void writeProtocolJson(std::ostream& out);
std::string protocolJson();

}  // namespace fs::protocol
