// The editor's key commands, without any window code: keys on a layer's parameter
// curves (SPEC §6) and on keyed ramps (the colour tab's key button). Every command is
// one undoable edit of the document's style.
#pragma once

#include <functional>
#include <string>
#include <utility>

#include "primshade/core/param.hpp"
#include "primshade/editor/timeline.hpp"

namespace primshade::editor {

class Document;

// The index of the key of `curve` within `tolerance` of x (the nearest), or -1.
int keyAt(const Curve& curve, double x, double tolerance);

// --- commands (undoable; `layer` out of range or nothing to change: no edit) -----------

// A key at x with the value the parameter has there (the look does not change): a constant
// parameter becomes a curve over `driverIfConstant` with this one key; a curve gets a key
// (none when one is already within `tolerance`).
void addKey(Document& doc, int layer, ParamId id, double x, Driver driverIfConstant = Driver::Time,
            double tolerance = 0);
// The key within `tolerance` of x gets the value y (clamped to the parameter's domain);
// without one, a key is added at x (a constant parameter becomes a curve over
// `driverIfConstant`). A drag of the keyed slider is one Document interaction.
void setKeyValue(Document& doc, int layer, ParamId id, double x, double y, double tolerance,
                 Driver driverIfConstant = Driver::Time);
// Moves key `key` of a curve to (x, y): x kept strictly between its neighbours, y in the
// parameter's domain. A drag in the curve editor is one Document interaction.
void moveKey(Document& doc, int layer, ParamId id, int key, double x, double y);
// Deletes key `key`; the last key's removal leaves the parameter constant at its value.
void deleteKey(Document& doc, int layer, ParamId id, int key);
// Keys the parameter on another driver: the keys' x map linearly from `from` (the old
// driver's domain) to `to`. A constant parameter becomes a curve with one key at to.first.
void setDriver(Document& doc, int layer, ParamId id, Driver driver, std::pair<double, double> from,
               std::pair<double, double> to);
// The interpolation between the curve's keys.
void setKeyInterpolation(Document& doc, int layer, ParamId id, Interpolation interpolation);
// The parameter becomes constant at its value for driver value x (no more keys).
void removeAnimation(Document& doc, int layer, ParamId id, double x);

// --- keyed ramps (the colour tab's key button) ------------------------------------------

// The index of the key of `ramp` within `tolerance` of x (the nearest), or -1.
int rampKeyAt(const RampCurve& ramp, double x, double tolerance);
// A key at x holding the ramp as it is there (evaluateRamp): a plain ramp becomes a ramp
// keyed on `driverIfPlain` with this one key; a keyed ramp gets a key (none when one is
// within `tolerance`).
void addRampKey(Document& doc, int layer, double x, Driver driverIfPlain = Driver::Time, double tolerance = 0);
// Deletes key `key` of a keyed ramp; the last key's removal leaves its ramp, plain.
void deleteRampKey(Document& doc, int layer, int key);
// Edits key `key` of a keyed ramp with `change` (the ramp editor's edits), keeping the
// keyed ramp valid (SPEC §6): a stop added or deleted is added (with the colour and alpha
// each key ramp has at that position) or deleted in every key; interpolation, domain,
// offset and slope (the first key's are used) are set on every key.
void editRampKey(Document& doc, int layer, int key, const std::string& label, const std::function<void(Ramp&)>& change);

}  // namespace primshade::editor
