// The mosquitto_* functions of <mosquitto.h> that ipc/mqtt uses, forwarding to the library
// loaded by mosquitto_lib_init (see mosquitto_loader.hpp). Calls before a successful
// mosquitto_lib_init reach only mosquitto_new, which then fails with ELIBACC.
#include "ipc/mqtt/mosquitto_loader.hpp"

#include <dlfcn.h>

#include <cerrno>
#include <string>

#include <mosquitto.h>

namespace imud::ipc {
namespace {

// The library's functions, resolved at once so that a missing one fails the load, not a call.
struct Table {
    decltype(&::mosquitto_lib_init) lib_init;
    decltype(&::mosquitto_new) make;
    decltype(&::mosquitto_destroy) destroy;
    decltype(&::mosquitto_int_option) int_option;
    decltype(&::mosquitto_username_pw_set) username_pw_set;
    decltype(&::mosquitto_will_set) will_set;
    decltype(&::mosquitto_tls_set) tls_set;
    decltype(&::mosquitto_connect_callback_set) connect_callback_set;
    decltype(&::mosquitto_disconnect_callback_set) disconnect_callback_set;
    decltype(&::mosquitto_publish_callback_set) publish_callback_set;
    decltype(&::mosquitto_log_callback_set) log_callback_set;
    decltype(&::mosquitto_connect_async) connect_async;
    decltype(&::mosquitto_disconnect) disconnect;
    decltype(&::mosquitto_publish) publish;
    decltype(&::mosquitto_socket) socket;
    decltype(&::mosquitto_want_write) want_write;
    decltype(&::mosquitto_loop_read) loop_read;
    decltype(&::mosquitto_loop_write) loop_write;
    decltype(&::mosquitto_loop_misc) loop_misc;
    decltype(&::mosquitto_strerror) strerror;
    decltype(&::mosquitto_connack_string) connack_string;
};

Table table{};
bool loaded = false;
std::string load_error;

template <typename F>
bool resolve(void* lib, const char* name, F& out) {
    out = reinterpret_cast<F>(dlsym(lib, name));
    if (!out) load_error = std::string("libmosquitto.so.1 has no ") + name;
    return out != nullptr;
}

bool resolve_all(void* lib, Table& t) {
    return resolve(lib, "mosquitto_lib_init", t.lib_init) &&
           resolve(lib, "mosquitto_new", t.make) && resolve(lib, "mosquitto_destroy", t.destroy) &&
           resolve(lib, "mosquitto_int_option", t.int_option) &&
           resolve(lib, "mosquitto_username_pw_set", t.username_pw_set) &&
           resolve(lib, "mosquitto_will_set", t.will_set) &&
           resolve(lib, "mosquitto_tls_set", t.tls_set) &&
           resolve(lib, "mosquitto_connect_callback_set", t.connect_callback_set) &&
           resolve(lib, "mosquitto_disconnect_callback_set", t.disconnect_callback_set) &&
           resolve(lib, "mosquitto_publish_callback_set", t.publish_callback_set) &&
           resolve(lib, "mosquitto_log_callback_set", t.log_callback_set) &&
           resolve(lib, "mosquitto_connect_async", t.connect_async) &&
           resolve(lib, "mosquitto_disconnect", t.disconnect) &&
           resolve(lib, "mosquitto_publish", t.publish) &&
           resolve(lib, "mosquitto_socket", t.socket) &&
           resolve(lib, "mosquitto_want_write", t.want_write) &&
           resolve(lib, "mosquitto_loop_read", t.loop_read) &&
           resolve(lib, "mosquitto_loop_write", t.loop_write) &&
           resolve(lib, "mosquitto_loop_misc", t.loop_misc) &&
           resolve(lib, "mosquitto_strerror", t.strerror) &&
           resolve(lib, "mosquitto_connack_string", t.connack_string);
}

}  // namespace

const char* mosquitto_load_error() { return load_error.c_str(); }

}  // namespace imud::ipc

using imud::ipc::table;

// Called once (std::call_once in mqtt_output.cpp), before any other.
int mosquitto_lib_init() {
    using namespace imud::ipc;
    void* lib = dlopen("libmosquitto.so.1", RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        load_error = std::string("cannot load libmosquitto.so.1: ") + dlerror();
        return MOSQ_ERR_NOT_SUPPORTED;
    }
    Table t{};
    if (!resolve_all(lib, t)) return MOSQ_ERR_NOT_SUPPORTED;
    table = t;
    loaded = true;
    load_error.clear();
    return table.lib_init();
}

mosquitto* mosquitto_new(const char* id, bool clean_session, void* obj) {
    if (!imud::ipc::loaded) {
        errno = ELIBACC;
        return nullptr;
    }
    return table.make(id, clean_session, obj);
}

void mosquitto_destroy(mosquitto* m) { table.destroy(m); }
int mosquitto_int_option(mosquitto* m, mosq_opt_t option, int value) {
    return table.int_option(m, option, value);
}
int mosquitto_username_pw_set(mosquitto* m, const char* user, const char* password) {
    return table.username_pw_set(m, user, password);
}
int mosquitto_will_set(mosquitto* m, const char* topic, int len, const void* payload, int qos,
                       bool retain) {
    return table.will_set(m, topic, len, payload, qos, retain);
}
int mosquitto_tls_set(mosquitto* m, const char* cafile, const char* capath, const char* certfile,
                      const char* keyfile, int (*pw)(char*, int, int, void*)) {
    return table.tls_set(m, cafile, capath, certfile, keyfile, pw);
}
void mosquitto_connect_callback_set(mosquitto* m, void (*cb)(mosquitto*, void*, int)) {
    table.connect_callback_set(m, cb);
}
void mosquitto_disconnect_callback_set(mosquitto* m, void (*cb)(mosquitto*, void*, int)) {
    table.disconnect_callback_set(m, cb);
}
void mosquitto_publish_callback_set(mosquitto* m, void (*cb)(mosquitto*, void*, int)) {
    table.publish_callback_set(m, cb);
}
void mosquitto_log_callback_set(mosquitto* m, void (*cb)(mosquitto*, void*, int, const char*)) {
    table.log_callback_set(m, cb);
}
int mosquitto_connect_async(mosquitto* m, const char* host, int port, int keepalive) {
    return table.connect_async(m, host, port, keepalive);
}
int mosquitto_disconnect(mosquitto* m) { return table.disconnect(m); }
int mosquitto_publish(mosquitto* m, int* mid, const char* topic, int len, const void* payload,
                      int qos, bool retain) {
    return table.publish(m, mid, topic, len, payload, qos, retain);
}
int mosquitto_socket(mosquitto* m) { return table.socket(m); }
bool mosquitto_want_write(mosquitto* m) { return table.want_write(m); }
int mosquitto_loop_read(mosquitto* m, int max_packets) { return table.loop_read(m, max_packets); }
int mosquitto_loop_write(mosquitto* m, int max_packets) { return table.loop_write(m, max_packets); }
int mosquitto_loop_misc(mosquitto* m) { return table.loop_misc(m); }
// Also for error texts before (or without) a load: the library's own words when it is there.
const char* mosquitto_strerror(int rc) {
    return imud::ipc::loaded ? table.strerror(rc) : "libmosquitto is not loaded";
}
const char* mosquitto_connack_string(int code) { return table.connack_string(code); }
