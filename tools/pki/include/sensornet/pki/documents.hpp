#pragma once
// The DDS Security 1.1 documents sensornet-pki signs (builtin Access-Permissions plugin):
// the governance document (9.4.1.2) and each node's permissions document (9.4.1.3), as text
// both Fast DDS 2.9 and Cyclone DDS 0.10 (Debian 12) accept. No I/O, no openssl.
//
// Element order. Fast DDS 2.9's parsers (src/cpp/security/accesscontrol/GovernanceParser.cpp,
// PermissionsParser.cpp, tinyxml2) walk the children in a fixed order and fail on any other
// element or order:
//   governance: dds > domain_access_rules (the only child) > domain_rule+ > domains,
//     allow_unauthenticated_participants, enable_join_access_control,
//     discovery_protection_kind, liveliness_protection_kind, rtps_protection_kind,
//     topic_access_rules > topic_rule+ > topic_expression, enable_discovery_protection,
//     enable_liveliness_protection, enable_read_access_control, enable_write_access_control,
//     metadata_protection_kind, data_protection_kind; nothing after the last one.
//   permissions: dds > permissions > grant(name)+ > subject_name, validity (not_before,
//     not_after), then allow_rule/deny_rule* (each: domains first, then publish/subscribe
//     criteria of topics/partitions), then default (required, last).
// Cyclone 0.10's parser (src/security/builtin_plugins/access_control/src/
// access_control_parser.c, callbacks over ddsrt_xmlp) does not care about order, but every
// element must be one it knows (an unknown one fails the whole document), the only
// attributes it takes are xmlns:xsi, xsi:noNamespaceSchemaLocation and grant's name, every
// governance element above is required, and a domain id must be in 0..230. So: exactly the
// elements above, in Fast DDS's order, no comments, no other attributes.

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "sensornet/pki/deployment.hpp"

namespace sensornet::pki {

// The certificate subject of a node as both vendors print it, and the <subject_name> of its
// grant: "CN=<name>,O=sensornet".
//
// Both vendors print the certificate's subject with OpenSSL's X509_NAME_print_ex(...,
// XN_FLAG_RFC2253) (Fast DDS: PKIDH.cpp, `XN_FLAG_RFC2253 & ~ASN1_STRFLGS_ESC_MSB` into
// cert_sn_rfc2253_; Cyclone: ac_get_certificate_subject_name() in access_control_utils.c).
// RFC 2253 writes the RDNs last first, so the certificate is made with -subj
// "/O=sensornet/CN=<name>" to print as "CN=<name>,O=sensornet". Then they compare:
//  - Fast DDS 2.9.1 (Debian's; the order-free DistinguishedName comparator came later, in
//    Fast DDS PR #3559, June 2023, and its messages are not in Debian's libfastrtps.so.2.9):
//    rfc2253_string_compare() in Permissions.cpp splits both strings at ',' and compares
//    the parts in order, blanks trimmed: the order must match.
//  - Cyclone 0.10: ac_check_subjects_are_equal() splits at ",/|" and looks every
//    name=value of the certificate up in the grant's subject, strcmp, nothing trimmed (later
//    versions compare the whole strings with strcmp).
// The one form every one of these accepts is the certificate's RFC 2253 string itself, with
// no blanks; sensornet-pki checks after signing that the certificate prints exactly this.
// (Tried with Debian 12's packages: each vendor, and each with the other, accepts these
// files; see tools/pki/pki_main.cpp for the one cross-vendor handshake limit.)
std::string subject_name(const std::string& node_name);
// The -subj argument of `openssl req` that prints as subject_name(node_name).
std::string openssl_subject(const std::string& node_name);
// The CA subjects, "CN=<deployment> Identity CA,O=sensornet" and the Permissions CA's.
std::string identity_ca_subject(const std::string& deployment);
std::string permissions_ca_subject(const std::string& deployment);
std::string openssl_identity_ca_subject(const std::string& deployment);
std::string openssl_permissions_ca_subject(const std::string& deployment);

// A permissions validity: from, until (UTC).
struct Validity {
  std::chrono::system_clock::time_point not_before;
  std::chrono::system_clock::time_point not_after;
};

// `days` from now. not_before is a day back: Fast DDS 2.9 reads <not_before> with
// std::get_time + std::mktime, i.e. in the device's local time zone, so a UTC time of now
// would not have begun yet on a device west of Greenwich (Cyclone reads it as UTC).
Validity validity_from_now(int days);

// "YYYY-MM-DDTHH:MM:SS" in UTC (xs:dateTime without a zone; Cyclone takes it as UTC).
std::string xml_datetime(std::chrono::system_clock::time_point t);

// The governance document: one domain_rule for `domains`, unauthenticated participants not
// allowed, join access control on, one topic_rule for "*" with discovery and liveliness
// protection and read/write access control on. Protection kinds:
//   encrypt: discovery, liveliness, metadata, data ENCRYPT;  sign: the same SIGN;
//   none: all NONE (authentication and access control only).
// rtps_protection_kind is NONE in every mode: protecting whole RTPS messages between Fast
// DDS and Cyclone is a known interoperability pain, and metadata (submessage) and data
// (payload) protection already cover every user sample.
std::string governance_xml(const std::vector<uint32_t>& domains, Protection protection);

// The permissions document of one node: one grant "<name>_grant" for subject_name(name),
// one allow_rule for `domains` with the role's publish and subscribe topics (an empty list
// gives no element), default DENY.
std::string permissions_xml(const std::string& node_name, const RoleRules& rules,
                            const std::vector<uint32_t>& domains, const Validity& validity);

// A revoked node's permissions: the grant with no rule at all, default DENY.
std::string revoked_permissions_xml(const std::string& node_name, const Validity& validity);

// The text of the first <element>...</element> in `xml` ("" when absent).
std::string element_text(const std::string& xml, const std::string& element);

}  // namespace sensornet::pki
