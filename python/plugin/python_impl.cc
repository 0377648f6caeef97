// The Python side of the `python` controller plugin (python_plugin.cc): one
// Python controller object driven through the CPython API. Built as a
// separate library that is NOT linked to libpython: inside a Python process
// (fathom.World) its Py* symbols resolve against the running interpreter; in
// the fathom CLI the plugin loads libpython globally first (python_plugin.cc).
// Every entry point takes the GIL itself (PyGILState_Ensure), so it works from
// the CLI's thread, from fathom.World.step (GIL released) and from VecEnv's
// worker threads.
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace {

struct Gil {
  Gil() : state(PyGILState_Ensure()) {}
  ~Gil() { PyGILState_Release(state); }
  PyGILState_STATE state;
};

// The pending Python exception as "Traceback (most recent call last): ...".
std::string TakeError() {
  PyObject *type = nullptr, *value = nullptr, *tb = nullptr;
  PyErr_Fetch(&type, &value, &tb);
  PyErr_NormalizeException(&type, &value, &tb);
  std::string out = "Python error";
  PyObject* mod = PyImport_ImportModule("traceback");
  if (mod && type) {
    PyObject* lines = PyObject_CallMethod(mod, "format_exception", "OOO", type, value ? value : Py_None,
                                          tb ? tb : Py_None);
    if (lines) {
      PyObject* empty = PyUnicode_FromString("");
      PyObject* joined = PyUnicode_Join(empty, lines);
      if (joined) {
        const char* s = PyUnicode_AsUTF8(joined);
        if (s) out = s;
      }
      Py_XDECREF(joined);
      Py_XDECREF(empty);
      Py_DECREF(lines);
    }
  }
  PyErr_Clear();
  Py_XDECREF(mod);
  Py_XDECREF(type);
  Py_XDECREF(value);
  Py_XDECREF(tb);
  while (!out.empty() && out.back() == '\n') out.pop_back();
  return out;
}

void SetError(char* err, size_t n, const std::string& msg) {
  if (!err || n == 0) return;
  std::snprintf(err, n, "%s", msg.c_str());
}

// numpy.array when numpy is importable (the arrays fathom.World's controllers get), else a list.
PyObject* List(const double* v, int n) {
  static PyObject* np_array = nullptr;
  static bool tried = false;
  if (!tried) {
    tried = true;
    PyObject* np = PyImport_ImportModule("numpy");
    if (np) {
      np_array = PyObject_GetAttrString(np, "array");
      Py_DECREF(np);
    }
    PyErr_Clear();
  }
  PyObject* l = PyList_New(n);
  for (int i = 0; i < n; ++i) PyList_SET_ITEM(l, i, PyFloat_FromDouble(v[i]));
  if (!np_array) return l;
  PyObject* a = PyObject_CallFunctionObjArgs(np_array, l, nullptr);
  Py_DECREF(l);
  if (!a) PyErr_Clear();
  return a ? a : List(v, n);
}

}  // namespace

extern "C" {

// Starts an interpreter when there is none (the fathom CLI), and leaves the
// GIL released so every entry point can take it.
__attribute__((visibility("default"))) void fathom_py_init() {
  if (!Py_IsInitialized()) {
    Py_InitializeEx(0);
    PyEval_SaveThread();
  }
}

// Imports `module_file` (a .py path) and makes `cls(**kwargs)`; kwargs_py is a
// Python expression for a dict ("{'kp': 2.0}"). Returns a new reference, or
// nullptr with the traceback in err.
__attribute__((visibility("default"))) void* fathom_py_create(const char* module_file, const char* cls,
                                                              const char* kwargs_py, char* err, size_t errlen) {
  Gil gil;
  PyObject* util = PyImport_ImportModule("importlib.util");
  PyObject *spec = nullptr, *mod = nullptr, *klass = nullptr, *kwargs = nullptr, *obj = nullptr, *args = nullptr;
  PyObject* globals = nullptr;
  std::string name = std::string("fathom_controller_") + cls;
  if (!util) goto fail;
  spec = PyObject_CallMethod(util, "spec_from_file_location", "ss", name.c_str(), module_file);
  if (!spec) goto fail;
  if (spec == Py_None) {
    PyErr_Format(PyExc_ImportError, "cannot import %s", module_file);
    goto fail;
  }
  mod = PyObject_CallMethod(util, "module_from_spec", "O", spec);
  if (!mod) goto fail;
  {
    PyObject* loader = PyObject_GetAttrString(spec, "loader");
    if (!loader) goto fail;
    PyObject* r = PyObject_CallMethod(loader, "exec_module", "O", mod);
    Py_DECREF(loader);
    if (!r) goto fail;
    Py_DECREF(r);
  }
  klass = PyObject_GetAttrString(mod, cls);
  if (!klass) goto fail;
  globals = PyDict_New();
  PyDict_SetItemString(globals, "__builtins__", PyEval_GetBuiltins());
  kwargs = PyRun_String(kwargs_py, Py_eval_input, globals, globals);
  if (!kwargs) goto fail;
  args = PyTuple_New(0);
  obj = PyObject_Call(klass, args, kwargs);
  if (!obj) goto fail;
  goto done;
fail:
  SetError(err, errlen, TakeError());
  obj = nullptr;
done:
  Py_XDECREF(args);
  Py_XDECREF(kwargs);
  Py_XDECREF(globals);
  Py_XDECREF(klass);
  Py_XDECREF(mod);
  Py_XDECREF(spec);
  Py_XDECREF(util);
  return obj;
}

// obj.compute(state, ref, t, dt) -> 6 numbers into out. 0 on success, else -1
// with the traceback in err.
__attribute__((visibility("default"))) int fathom_py_compute(void* obj, const double* state, const double* ref,
                                                             double t, double dt, double* out, char* err,
                                                             size_t errlen) {
  Gil gil;
  PyObject* s = List(state, 12);
  PyObject* r = List(ref, 12);
  PyObject* res = PyObject_CallMethod(static_cast<PyObject*>(obj), "compute", "OOdd", s, r, t, dt);
  Py_DECREF(s);
  Py_DECREF(r);
  if (!res) {
    SetError(err, errlen, TakeError());
    return -1;
  }
  PyObject* seq = PySequence_Fast(res, "compute() must return a sequence of 6 numbers");
  Py_DECREF(res);
  if (!seq) {
    SetError(err, errlen, TakeError());
    return -1;
  }
  if (PySequence_Fast_GET_SIZE(seq) != 6) {
    Py_DECREF(seq);
    SetError(err, errlen, "compute() returned " + std::to_string(PySequence_Fast_GET_SIZE(seq)) +
                              " values, expected 6 (X Y Z K M N)");
    return -1;
  }
  for (int i = 0; i < 6; ++i) {
    out[i] = PyFloat_AsDouble(PySequence_Fast_GET_ITEM(seq, i));
    if (PyErr_Occurred()) {
      Py_DECREF(seq);
      SetError(err, errlen, TakeError());
      return -1;
    }
  }
  Py_DECREF(seq);
  return 0;
}

// obj.reset() if it has one.
__attribute__((visibility("default"))) int fathom_py_reset(void* obj, char* err, size_t errlen) {
  Gil gil;
  PyObject* o = static_cast<PyObject*>(obj);
  if (!PyObject_HasAttrString(o, "reset")) return 0;
  PyObject* r = PyObject_CallMethod(o, "reset", nullptr);
  if (!r) {
    SetError(err, errlen, TakeError());
    return -1;
  }
  Py_DECREF(r);
  return 0;
}

// pickle.dumps(obj.__dict__): the object's running state, into a malloc'd
// buffer (*out, *n; the caller frees it). 0 on success, else -1 with the
// traceback in err.
__attribute__((visibility("default"))) int fathom_py_dumps(void* obj, char** out, size_t* n, char* err,
                                                           size_t errlen) {
  Gil gil;
  PyObject* o = static_cast<PyObject*>(obj);
  PyObject* pickle = PyImport_ImportModule("pickle");
  PyObject* dict = pickle ? PyObject_GetAttrString(o, "__dict__") : nullptr;
  PyObject* bytes = dict ? PyObject_CallMethod(pickle, "dumps", "O", dict) : nullptr;
  int rc = -1;
  char* data = nullptr;
  Py_ssize_t size = 0;
  if (bytes && PyBytes_AsStringAndSize(bytes, &data, &size) == 0) {
    *out = static_cast<char*>(std::malloc(static_cast<size_t>(size) + 1));
    std::memcpy(*out, data, static_cast<size_t>(size));
    *n = static_cast<size_t>(size);
    rc = 0;
  } else {
    SetError(err, errlen, "the controller's attributes (__dict__) cannot be pickled: " + TakeError());
  }
  Py_XDECREF(bytes);
  Py_XDECREF(dict);
  Py_XDECREF(pickle);
  return rc;
}

// obj.__dict__ = pickle.loads(data) (cleared, then updated: the same object).
__attribute__((visibility("default"))) int fathom_py_loads(void* obj, const char* data, size_t n, char* err,
                                                           size_t errlen) {
  Gil gil;
  PyObject* o = static_cast<PyObject*>(obj);
  PyObject* pickle = PyImport_ImportModule("pickle");
  PyObject* bytes = PyBytes_FromStringAndSize(data, static_cast<Py_ssize_t>(n));
  PyObject* state = pickle && bytes ? PyObject_CallMethod(pickle, "loads", "O", bytes) : nullptr;
  PyObject* dict = state ? PyObject_GetAttrString(o, "__dict__") : nullptr;
  int rc = -1;
  if (dict && PyDict_Check(dict) && PyDict_Check(state)) {
    PyDict_Clear(dict);
    rc = PyDict_Update(dict, state);
  }
  if (rc != 0) SetError(err, errlen, "cannot restore the controller's attributes: " + TakeError());
  Py_XDECREF(dict);
  Py_XDECREF(state);
  Py_XDECREF(bytes);
  Py_XDECREF(pickle);
  return rc;
}

__attribute__((visibility("default"))) void fathom_py_release(void* obj) {
  if (!obj || !Py_IsInitialized()) return;
  Gil gil;
  Py_DECREF(static_cast<PyObject*>(obj));
}

}  // extern "C"
