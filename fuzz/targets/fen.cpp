// FEN positions (sdof's chess tutor: reference/sdof/chess.h parse_fen). The input is the FEN
// text. A position that parses must be a valid object: one king per side, the en passant square
// on rank 3 or 6, clocks in range, and a board that writes back (fen_letter) to a placement that
// parses to the same board; the attack generator must agree with itself on it: a square is in
// attacked_squares(by) iff attackers(square, by) is non-empty, every attacker is a piece of `by`,
// and related_pieces(threatening / covering) are the opponent's / the own side's attackers.
#include "common/fuzz_io.h"
#include "reference/sdof/chess.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

namespace {

using namespace fcv::sdof::chess;

[[noreturn]] void bad(const char* what) {
  std::fprintf(stderr, "fcv-fuzz: parse_fen returned an invalid position: %s\n", what);
  std::abort();
}

Colour other(Colour c) { return c == Colour::White ? Colour::Black : Colour::White; }

// The placement field of a board (FEN field 1), from fen_letter.
std::string placement_of(const Position& p) {
  std::string out;
  for (int rank = 7; rank >= 0; --rank) {
    int empty = 0;
    for (int file = 0; file < 8; ++file) {
      const auto& sq = p.board[std::size_t(file + 8 * rank)];
      if (!sq) {
        ++empty;
        continue;
      }
      if (empty) out += char('0' + empty);
      empty = 0;
      out += fen_letter(*sq);
    }
    if (empty) out += char('0' + empty);
    if (rank) out += '/';
  }
  return out;
}

void check_position(const Position& p) {
  for (Colour c : {Colour::White, Colour::Black})
    if (std::count(p.board.begin(), p.board.end(), std::optional<Piece>(Piece{Kind::King, c})) != 1) bad("not one king per side");
  if (p.en_passant && (*p.en_passant < 0 || *p.en_passant > 63 || (rank_of(*p.en_passant) != 2 && rank_of(*p.en_passant) != 5)))
    bad("en passant square not on rank 3 or 6");
  if (p.halfmove_clock < 0 || p.fullmove_number < 1) bad("clocks out of range");
  const Position again = parse_fen(placement_of(p) + " w - - 0 1", "round trip");
  if (again.board != p.board) bad("the board does not write back to the same placement");
  for (Colour by : {Colour::White, Colour::Black}) {
    const std::vector<Square> attacked = attacked_squares(p, by);
    if (!std::is_sorted(attacked.begin(), attacked.end()) || std::adjacent_find(attacked.begin(), attacked.end()) != attacked.end())
      bad("attacked_squares not ascending and distinct");
    for (Square s = 0; s < 64; ++s) {
      const std::vector<Square> from = attackers(p, s, by);
      if (!std::is_sorted(from.begin(), from.end())) bad("attackers not ascending");
      for (Square a : from)
        if (a < 0 || a > 63 || a == s || !p.board[std::size_t(a)] || p.board[std::size_t(a)]->colour != by) bad("an attacker is not a piece of its side");
      if (std::binary_search(attacked.begin(), attacked.end(), s) != !from.empty()) bad("attacked_squares and attackers disagree");
      if (const auto& piece = p.board[std::size_t(s)]; piece && by == piece->colour) {
        if (related_pieces(p, s, Relation::Covering) != from) bad("covering pieces are not the own side's attackers");
        if (related_pieces(p, s, Relation::Threatening) != attackers(p, s, other(by))) bad("threatening pieces are not the opponent's attackers");
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  const std::string fen(reinterpret_cast<const char*>(data), size);
  fcv::fuzz::run_contract([&] { check_position(parse_fen(fen, "in.fen")); });
  return 0;
}
