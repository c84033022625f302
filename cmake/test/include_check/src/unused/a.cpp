// Declares low but includes nothing of it.
