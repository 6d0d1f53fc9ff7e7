#include "sensornet/pki/documents.hpp"

#include <ctime>
#include <sstream>

namespace sensornet::pki {
namespace {

constexpr const char* kOrganization = "sensornet";
constexpr const char* kXsi = "http://www.w3.org/2001/XMLSchema-instance";
constexpr const char* kGovernanceXsd =
    "http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd";
constexpr const char* kPermissionsXsd =
    "http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd";

std::string escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string open_dds(const char* xsd) {
  return std::string("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<dds xmlns:xsi=\"") + kXsi +
         "\" xsi:noNamespaceSchemaLocation=\"" + xsd + "\">\n";
}

void domains_xml(std::ostringstream& out, const std::vector<uint32_t>& domains,
                 const std::string& indent) {
  out << indent << "<domains>\n";
  for (const auto id : domains) out << indent << "  <id>" << id << "</id>\n";
  out << indent << "</domains>\n";
}

void criteria_xml(std::ostringstream& out, const char* element,
                  const std::vector<std::string>& topics) {
  if (topics.empty()) return;  // an empty <publish>/<subscribe> would allow nothing anyway
  out << "        <" << element << ">\n          <topics>\n";
  for (const auto& topic : topics) out << "            <topic>" << escape(topic) << "</topic>\n";
  out << "          </topics>\n        </" << element << ">\n";
}

void grant_head(std::ostringstream& out, const std::string& node_name, const Validity& validity) {
  out << open_dds(kPermissionsXsd) << "  <permissions>\n";
  out << "    <grant name=\"" << escape(node_name) << "_grant\">\n";
  out << "      <subject_name>" << escape(subject_name(node_name)) << "</subject_name>\n";
  out << "      <validity>\n";
  out << "        <not_before>" << xml_datetime(validity.not_before) << "</not_before>\n";
  out << "        <not_after>" << xml_datetime(validity.not_after) << "</not_after>\n";
  out << "      </validity>\n";
}

void grant_tail(std::ostringstream& out) {
  out << "      <default>DENY</default>\n    </grant>\n  </permissions>\n</dds>\n";
}

}  // namespace

std::string subject_name(const std::string& node_name) {
  return "CN=" + node_name + ",O=" + kOrganization;
}
std::string openssl_subject(const std::string& node_name) {
  return std::string("/O=") + kOrganization + "/CN=" + node_name;
}
std::string identity_ca_subject(const std::string& deployment) {
  return subject_name(deployment + " Identity CA");
}
std::string permissions_ca_subject(const std::string& deployment) {
  return subject_name(deployment + " Permissions CA");
}
std::string openssl_identity_ca_subject(const std::string& deployment) {
  return openssl_subject(deployment + " Identity CA");
}
std::string openssl_permissions_ca_subject(const std::string& deployment) {
  return openssl_subject(deployment + " Permissions CA");
}

Validity validity_from_now(int days) {
  const auto now = std::chrono::system_clock::now();
  return {now - std::chrono::hours(24), now + std::chrono::hours(24) * days};
}

std::string xml_datetime(std::chrono::system_clock::time_point t) {
  const std::time_t seconds = std::chrono::system_clock::to_time_t(t);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%S", &utc);
  return buffer;
}

std::string governance_xml(const std::vector<uint32_t>& domains, Protection protection) {
  const char* kind = protection == Protection::kEncrypt ? "ENCRYPT"
                     : protection == Protection::kSign  ? "SIGN"
                                                        : "NONE";
  std::ostringstream out;
  out << open_dds(kGovernanceXsd);
  out << "  <domain_access_rules>\n    <domain_rule>\n";
  domains_xml(out, domains, "      ");
  out << "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
      << "      <enable_join_access_control>true</enable_join_access_control>\n"
      << "      <discovery_protection_kind>" << kind << "</discovery_protection_kind>\n"
      << "      <liveliness_protection_kind>" << kind
      << "</liveliness_protection_kind>\n"
      // NONE in every mode: see governance_xml() in documents.hpp.
      << "      <rtps_protection_kind>NONE</rtps_protection_kind>\n"
      << "      <topic_access_rules>\n        <topic_rule>\n"
      << "          <topic_expression>*</topic_expression>\n"
      << "          <enable_discovery_protection>true</enable_discovery_protection>\n"
      << "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
      << "          <enable_read_access_control>true</enable_read_access_control>\n"
      << "          <enable_write_access_control>true</enable_write_access_control>\n"
      << "          <metadata_protection_kind>" << kind << "</metadata_protection_kind>\n"
      << "          <data_protection_kind>" << kind << "</data_protection_kind>\n"
      << "        </topic_rule>\n      </topic_access_rules>\n"
      << "    </domain_rule>\n  </domain_access_rules>\n</dds>\n";
  return out.str();
}

std::string permissions_xml(const std::string& node_name, const RoleRules& rules,
                            const std::vector<uint32_t>& domains, const Validity& validity) {
  std::ostringstream out;
  grant_head(out, node_name, validity);
  out << "      <allow_rule>\n";
  domains_xml(out, domains, "        ");
  criteria_xml(out, "publish", rules.publish);
  criteria_xml(out, "subscribe", rules.subscribe);
  out << "      </allow_rule>\n";
  grant_tail(out);
  return out.str();
}

std::string revoked_permissions_xml(const std::string& node_name, const Validity& validity) {
  std::ostringstream out;
  grant_head(out, node_name, validity);
  grant_tail(out);
  return out.str();
}

std::string element_text(const std::string& xml, const std::string& element) {
  const std::string open = "<" + element + ">", close = "</" + element + ">";
  const auto begin = xml.find(open);
  if (begin == std::string::npos) return "";
  const auto end = xml.find(close, begin + open.size());
  if (end == std::string::npos) return "";
  return xml.substr(begin + open.size(), end - begin - open.size());
}

}  // namespace sensornet::pki
