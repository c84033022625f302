#pragma once
// An internal header of the layer low.
