#pragma once
// A test header of the layer low.
