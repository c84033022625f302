#pragma once
// A public header of the layer low.
