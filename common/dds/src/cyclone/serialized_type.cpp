#include "serialized_type.hpp"

#include <dds/ddsi/ddsi_serdata.h>
#include <dds/ddsi/ddsi_sertype.h>
#include <dds/ddsi/q_radmin.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <new>
#include <string>
#include <vector>

#include "../serialized_padding.hpp"
#include "sensornet/dds/backend.hpp"

namespace sensornet::dds::cyclone {
namespace {

struct Serdata : ddsi_serdata {
  std::vector<unsigned char> bytes;  // encapsulation header first
};

Serdata* make_serdata(const ddsi_sertype* type, ddsi_serdata_kind kind) {
  auto* d = new Serdata();
  ddsi_serdata_init(d, type, kind);
  return d;
}

const Serdata* as_serdata(const ddsi_serdata* d) { return static_cast<const Serdata*>(d); }

// --- serdata: the bytes as they are -----------------------------------------------
bool eqkey(const ddsi_serdata*, const ddsi_serdata*) { return true; }  // keyless: one instance

uint32_t get_size(const ddsi_serdata* d) {
  return static_cast<uint32_t>(as_serdata(d)->bytes.size());
}

// A received sample, in fragments that may overlap: each adds what lies past the last.
ddsi_serdata* from_ser(const ddsi_sertype* type, ddsi_serdata_kind kind, const nn_rdata* fragchain,
                       size_t size) {
  Serdata* d = make_serdata(type, kind);
  d->bytes.resize(size);
  uint32_t done = 0;
  for (const nn_rdata* f = fragchain; f != nullptr; f = f->nextfrag) {
    if (f->maxp1 <= done) continue;
    if (f->min > done) break;  // a gap (Cyclone hands over complete samples only): zeros stay
    const auto* payload = NN_RMSG_PAYLOADOFF(f->rmsg, NN_RDATA_PAYLOAD_OFF(f));
    const uint32_t end = std::min<uint32_t>(f->maxp1, static_cast<uint32_t>(size));
    if (end > done) std::memcpy(d->bytes.data() + done, payload + (done - f->min), end - done);
    done = std::max(done, f->maxp1);
  }
  return d;
}

ddsi_serdata* from_ser_iov(const ddsi_sertype* type, ddsi_serdata_kind kind,
                           ddsrt_msg_iovlen_t niov, const ddsrt_iovec_t* iov, size_t size) {
  Serdata* d = make_serdata(type, kind);
  d->bytes.reserve(size);
  for (ddsrt_msg_iovlen_t i = 0; i < niov; ++i) {
    const auto* p = static_cast<const unsigned char*>(iov[i].iov_base);
    d->bytes.insert(d->bytes.end(), p, p + iov[i].iov_len);
  }
  d->bytes.resize(size);
  return d;
}

ddsi_serdata* from_keyhash(const ddsi_sertype*, const ddsi_keyhash*) {
  return nullptr;  // keyless: no instance is ever named by a key hash
}

ddsi_serdata* from_sample(const ddsi_sertype* type, ddsi_serdata_kind kind, const void* sample) {
  const auto& bytes = static_cast<const SerializedSample*>(sample)->bytes;
  Serdata* d = make_serdata(type, kind);
  if (kind == SDK_DATA) d->bytes = detail::pad_for_wire(bytes);
  return d;
}

void to_ser(const ddsi_serdata* d, size_t off, size_t sz, void* buf) {
  // Past the end (the protocol pads to 4 bytes): zeros.
  const auto& bytes = as_serdata(d)->bytes;
  const size_t have = off < bytes.size() ? std::min(sz, bytes.size() - off) : 0;
  if (have > 0) std::memcpy(buf, bytes.data() + off, have);
  if (have < sz) std::memset(static_cast<unsigned char*>(buf) + have, 0, sz - have);
}

ddsi_serdata* to_ser_ref(const ddsi_serdata* d, size_t off, size_t sz, ddsrt_iovec_t* ref) {
  // Written samples are padded already (from_sample), so a reference never reaches past them.
  auto* self = const_cast<Serdata*>(as_serdata(d));
  ref->iov_base = self->bytes.data() + off;
  ref->iov_len = static_cast<ddsrt_iov_len_t>(sz);
  return ddsi_serdata_ref(d);
}

void to_ser_unref(ddsi_serdata* d, const ddsrt_iovec_t*) { ddsi_serdata_unref(d); }

bool to_sample(const ddsi_serdata* d, void* sample, void**, void*) {
  auto& bytes = static_cast<SerializedSample*>(sample)->bytes;
  bytes.assign(as_serdata(d)->bytes.begin(), as_serdata(d)->bytes.end());
  detail::unpad_from_wire(bytes);
  return true;
}

ddsi_serdata* to_untyped(const ddsi_serdata* d) {
  // Keyless, so the untyped form (a key's) is empty.
  Serdata* u = make_serdata(d->type, SDK_KEY);
  u->type = nullptr;
  return u;
}

bool untyped_to_sample(const ddsi_sertype*, const ddsi_serdata*, void* sample, void**, void*) {
  static_cast<SerializedSample*>(sample)->bytes.clear();
  return true;
}

void free_serdata(ddsi_serdata* d) { delete static_cast<Serdata*>(d); }

size_t print(const ddsi_sertype*, const ddsi_serdata* d, char* buf, size_t size) {
  const int n = std::snprintf(buf, size, "(%zu bytes)", as_serdata(d)->bytes.size());
  return n < 0 ? 0 : static_cast<size_t>(n);
}

void get_keyhash(const ddsi_serdata*, ddsi_keyhash* buf, bool) {
  std::memset(buf->value, 0, sizeof buf->value);
}

const ddsi_serdata_ops kSerdataOps = {
    &eqkey,        &get_size,   &from_ser,     &from_ser_iov, &from_keyhash, &from_sample,
    &to_ser,       &to_ser_ref, &to_ser_unref, &to_sample,    &to_untyped,   &untyped_to_sample,
    &free_serdata, &print,      &get_keyhash,
#ifdef DDS_HAS_SHM
    nullptr,  // Iceoryx: not configured by sensornet
    nullptr,
#endif
};

// --- sertype: arrays of SerializedSample, for the typed read/take calls --------------
void free_type(ddsi_sertype* t) {
  ddsi_sertype_fini(t);
  delete t;
}

void zero_samples(const ddsi_sertype*, void* samples, size_t count) {
  auto* s = static_cast<SerializedSample*>(samples);
  for (size_t i = 0; i < count; ++i) s[i].bytes.clear();
}

void realloc_samples(void** ptrs, const ddsi_sertype*, void* old, size_t oldcount, size_t count) {
  auto* fresh = new SerializedSample[count];
  auto* previous = static_cast<SerializedSample*>(old);
  for (size_t i = 0; i < std::min(oldcount, count); ++i) fresh[i] = std::move(previous[i]);
  delete[] previous;
  for (size_t i = 0; i < count; ++i) ptrs[i] = &fresh[i];
}

void free_samples(const ddsi_sertype*, void** ptrs, size_t count, dds_free_op_t op) {
  if (count == 0) return;
  auto* first = static_cast<SerializedSample*>(ptrs[0]);
  if (op & DDS_FREE_ALL_BIT) {
    delete[] first;
  } else if (op & DDS_FREE_CONTENTS_BIT) {
    for (size_t i = 0; i < count; ++i) static_cast<SerializedSample*>(ptrs[i])->bytes.clear();
  }
}

bool equal(const ddsi_sertype*, const ddsi_sertype*) { return true; }  // the names decide
uint32_t hash(const ddsi_sertype*) { return 0; }

size_t serialized_size(const ddsi_sertype*, const void* sample) {
  return static_cast<const SerializedSample*>(sample)->bytes.size();
}

bool serialize_into(const ddsi_sertype*, const void* sample, void* dst, size_t size) {
  const auto& bytes = static_cast<const SerializedSample*>(sample)->bytes;
  if (size < bytes.size()) return false;
  std::memcpy(dst, bytes.data(), bytes.size());
  return true;
}

const ddsi_sertype_ops kSertypeOps = {
    ddsi_sertype_v0,  nullptr,         &free_type, &zero_samples,
    &realloc_samples, &free_samples,   &equal,     &hash,
    nullptr,  // no type information: matched by name, as ROS 2's readers match
    nullptr,          nullptr,
    nullptr,  // one data representation: the bytes'
    &serialized_size, &serialize_into,
};

}  // namespace

ddsi_sertype* make_serialized_type(std::string_view type_name) {
  auto* t = new ddsi_sertype();
  ddsi_sertype_init(t, std::string(type_name).c_str(), &kSertypeOps, &kSerdataOps, true);
  return t;
}

}  // namespace sensornet::dds::cyclone
