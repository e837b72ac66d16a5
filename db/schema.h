#pragma once
// The database schema and its forward migrations, versioned by PRAGMA user_version.
// docs/database.md describes every table.
namespace shearlab::db {

class Database;

// The version this build creates and understands.
int schema_version();

// Brings a read-write database up to schema_version(), one migration per version, each
// in its own transaction. Refuses a database newer than this build.
void migrate(Database& db);

}  // namespace shearlab::db
