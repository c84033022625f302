#pragma once
// The shared test code.
