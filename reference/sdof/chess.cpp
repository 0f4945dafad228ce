// FEN parsing and attacks (chess.h).
#include "reference/sdof/chess.h"

#include "core/error.h"

#include <algorithm>
#include <cctype>
#include <sstream>

namespace fcv::sdof::chess {

namespace {

constexpr const char* kFenFieldNames[6] = {"piece placement", "side to move", "castling", "en passant", "halfmove clock",
                                          "fullmove number"};

[[noreturn]] void fen_fail(const std::string& where, int field, const std::string& expected, const std::string& got) {
  fail_input(where, "FEN field " + std::to_string(field + 1) + " (" + kFenFieldNames[field] + "): expected " + expected + ", got \"" +
                        got + "\"");
}

std::optional<Piece> piece_of_letter(char c) {
  const bool white = std::isupper(static_cast<unsigned char>(c)) != 0;
  const Colour colour = white ? Colour::White : Colour::Black;
  switch (std::tolower(static_cast<unsigned char>(c))) {
    case 'p': return Piece{Kind::Pawn, colour};
    case 'n': return Piece{Kind::Knight, colour};
    case 'b': return Piece{Kind::Bishop, colour};
    case 'r': return Piece{Kind::Rook, colour};
    case 'q': return Piece{Kind::Queen, colour};
    case 'k': return Piece{Kind::King, colour};
    default: return std::nullopt;
  }
}

int count_field(const std::string& text, const std::string& where, int field, int min) {
  std::size_t used = 0;
  long v = -1;
  try {
    v = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || !std::isdigit(static_cast<unsigned char>(text[0])) || v < min || v > 100000)
    fen_fail(where, field, "a whole number >= " + std::to_string(min), text);
  return int(v);
}

// Steps (file, rank) of the pieces' moves.
constexpr int kKnightSteps[8][2] = {{1, 2}, {2, 1}, {2, -1}, {1, -2}, {-1, -2}, {-2, -1}, {-2, 1}, {-1, 2}};
constexpr int kKingSteps[8][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}, {0, -1}, {1, -1}};
constexpr int kDiagonals[4][2] = {{1, 1}, {-1, 1}, {-1, -1}, {1, -1}};
constexpr int kLines[4][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};

std::optional<Square> offset(Square s, int df, int dr) {
  const int f = file_of(s) + df, r = rank_of(s) + dr;
  if (f < 0 || f > 7 || r < 0 || r > 7) return std::nullopt;
  return f + 8 * r;
}

bool holds(const Position& p, std::optional<Square> s, Kind kind, Colour by) {
  return s && p.board[std::size_t(*s)] && *p.board[std::size_t(*s)] == Piece{kind, by};
}

// Along each direction from `target`, the first occupied square, if it holds one of `kinds` of `by`.
void slider_attackers(const Position& p, Square target, Colour by, const int (&dirs)[4][2], Kind a, Kind b, std::vector<Square>& out) {
  for (const auto& d : dirs) {
    for (std::optional<Square> s = offset(target, d[0], d[1]); s; s = offset(*s, d[0], d[1])) {
      const auto& occupant = p.board[std::size_t(*s)];
      if (!occupant) continue;
      if (occupant->colour == by && (occupant->kind == a || occupant->kind == b)) out.push_back(*s);
      break;  // blocked
    }
  }
}

}  // namespace

std::string square_name(Square s) { return std::string{char('a' + file_of(s)), char('1' + rank_of(s))}; }

std::optional<Square> parse_square(const std::string& name) {
  if (name.size() != 2 || name[0] < 'a' || name[0] > 'h' || name[1] < '1' || name[1] > '8') return std::nullopt;
  return (name[0] - 'a') + 8 * (name[1] - '1');
}

Position parse_fen(const std::string& fen, const std::string& where) {
  std::istringstream in(fen);
  std::vector<std::string> fields;
  for (std::string f; in >> f;) fields.push_back(f);
  if (fields.size() != 6)
    fail_input(where, "a FEN has 6 fields (placement, side, castling, en passant, halfmove clock, fullmove number) separated by "
                      "spaces; got " + std::to_string(fields.size()) + " in \"" + fen + "\"");
  Position p;
  // 1: ranks 8 to 1, separated by '/', each 8 squares of piece letters and digits 1-8 (empty runs)
  const std::string& placement = fields[0];
  int rank = 7, file = 0;
  for (char c : placement) {
    if (c == '/') {
      if (file != 8) fen_fail(where, 0, "8 squares in rank " + std::to_string(rank + 1), placement);
      if (--rank < 0) fen_fail(where, 0, "8 ranks separated by '/'", placement);
      file = 0;
    } else if (c >= '1' && c <= '8') {
      file += c - '0';
      if (file > 8) fen_fail(where, 0, "8 squares in rank " + std::to_string(rank + 1), placement);
    } else if (const auto piece = piece_of_letter(c)) {
      if (file > 7) fen_fail(where, 0, "8 squares in rank " + std::to_string(rank + 1), placement);
      p.board[std::size_t(file + 8 * rank)] = piece;
      ++file;
    } else {
      fen_fail(where, 0, "piece letters PNBRQK / pnbrqk, digits 1-8 and '/' (found '" + std::string(1, c) + "')", placement);
    }
  }
  if (rank != 0 || file != 8) fen_fail(where, 0, "8 ranks of 8 squares", placement);
  for (Colour c : {Colour::White, Colour::Black}) {
    int kings = 0;
    for (const auto& sq : p.board) kings += sq && *sq == Piece{Kind::King, c};
    if (kings != 1) fen_fail(where, 0, std::string("exactly one ") + (c == Colour::White ? "white king (K)" : "black king (k)"), placement);
  }
  // 2
  if (fields[1] != "w" && fields[1] != "b") fen_fail(where, 1, "\"w\" or \"b\"", fields[1]);
  p.side_to_move = fields[1] == "w" ? Colour::White : Colour::Black;
  // 3: "-" or a subset of KQkq in that order
  if (fields[2] != "-") {
    const std::string order = "KQkq";
    std::size_t next = 0;
    for (char c : fields[2]) {
      const std::size_t at = order.find(c, next);
      if (at == std::string::npos) fen_fail(where, 2, "\"-\" or letters of KQkq in that order, each at most once", fields[2]);
      next = at + 1;
      (c == 'K' ? p.castling.white_king_side : c == 'Q' ? p.castling.white_queen_side : c == 'k' ? p.castling.black_king_side
                                                                                               : p.castling.black_queen_side) = true;
    }
  }
  // 4: "-" or the square passed over: rank 6 when white is to move (black just moved), rank 3 otherwise
  if (fields[3] != "-") {
    const auto s = parse_square(fields[3]);
    const int expected_rank = p.side_to_move == Colour::White ? 5 : 2;
    if (!s || rank_of(*s) != expected_rank)
      fen_fail(where, 3, std::string("\"-\" or a square on rank ") + (expected_rank == 5 ? "6" : "3") + " (the side to move is " +
                             (p.side_to_move == Colour::White ? "white" : "black") + ")", fields[3]);
    p.en_passant = s;
  }
  p.halfmove_clock = count_field(fields[4], where, 4, 0);
  p.fullmove_number = count_field(fields[5], where, 5, 1);
  return p;
}

std::vector<Square> attackers(const Position& p, Square target, Colour by) {
  std::vector<Square> out;
  // a pawn of `by` attacks diagonally forward: it stands one rank behind the target (from its side)
  const int behind = by == Colour::White ? -1 : 1;
  for (int df : {-1, 1})
    if (const auto s = offset(target, df, behind); holds(p, s, Kind::Pawn, by)) out.push_back(*s);
  for (const auto& st : kKnightSteps)
    if (const auto s = offset(target, st[0], st[1]); holds(p, s, Kind::Knight, by)) out.push_back(*s);
  for (const auto& st : kKingSteps)
    if (const auto s = offset(target, st[0], st[1]); holds(p, s, Kind::King, by)) out.push_back(*s);
  slider_attackers(p, target, by, kDiagonals, Kind::Bishop, Kind::Queen, out);
  slider_attackers(p, target, by, kLines, Kind::Rook, Kind::Queen, out);
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<Square> attacked_squares(const Position& p, Colour by) {
  std::vector<Square> out;
  for (Square s = 0; s < 64; ++s)
    if (!attackers(p, s, by).empty()) out.push_back(s);
  return out;
}

std::vector<Square> related_pieces(const Position& p, Square square, Relation relation) {
  const auto& piece = p.board[std::size_t(square)];
  if (!piece) return {};
  const Colour own = piece->colour, other = own == Colour::White ? Colour::Black : Colour::White;
  return attackers(p, square, relation == Relation::Threatening ? other : own);
}

char fen_letter(const Piece& piece) {
  constexpr char kLetters[] = "pnbrqk";
  const char c = kLetters[int(piece.kind)];
  return piece.colour == Colour::White ? char(std::toupper(static_cast<unsigned char>(c))) : c;
}

std::string symbol_utf8(const Piece& piece, bool solid) {
  // U+2654.. white king, queen, rook, bishop, knight, pawn; U+265A.. the same in black
  constexpr int kOrder[] = {5, 4, 3, 2, 1, 0};  // Kind (pawn..king) -> offset from the king
  const bool black_symbol = solid || piece.colour == Colour::Black;
  const unsigned code = 0x2654u + (black_symbol ? 6u : 0u) + unsigned(kOrder[int(piece.kind)]);
  // three-byte UTF-8 (U+0800..U+FFFF)
  return std::string{char(0xE0 | (code >> 12)), char(0x80 | ((code >> 6) & 0x3F)), char(0x80 | (code & 0x3F))};
}

}  // namespace fcv::sdof::chess
